#pragma once
// MATLAB identifiers for famvr's column, field and file names: a letter first,
// then letters, digits and underscores, at most 63 characters (namelengthmax).
// Units stay in the name as in the CSV (IAE_rad_s, P_plus_1_kPa).

#include <set>
#include <string>

namespace famvr {

inline constexpr size_t kMatlabNameLengthMax = 63;

/// Every other character becomes '_' ("trajectory.duration_s" -> "trajectory_duration_s"),
/// a name not starting with a letter gets an "x" in front ("2nd" -> "x2nd", "" -> "x"),
/// and the result is cut to 63 characters.
std::string MatlabIdentifier(const std::string& name);

/// Distinct identifiers within one struct: MatlabIdentifier, then "_2", "_3", ...
/// (keeping 63 characters) for a name already taken.
class MatlabNameSet {
 public:
  std::string Add(const std::string& original);

 private:
  std::set<std::string> taken_;
};

}  // namespace famvr
