#pragma once
// The numeric-field layer: every number famvr reads from a file or a flag is
// parsed as plain decimal text (no hex, no octal, no spaces), must be finite and
// must lie in the physical range of its field. The ranges of the fields are
// listed in docs/input_ranges.md; a message names the field and the value.

#include <string>
#include <string_view>

namespace famvr {

/// An interval of admissible values; `lo_open` / `hi_open`: the bound itself is excluded.
struct NumericRange {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
  /// ">= 0 and <= 10000", "> 0 and <= 1".
  std::string Text() const;
};

/// Physical ranges shared by files and flags (docs/input_ranges.md).
namespace ranges {
inline constexpr NumericRange kMassKg{0.0, 1e4};                     ///< m_arm, M_ext, m_pulley [kg]
inline constexpr NumericRange kLengthM{0.0, 100.0, true};            ///< L_arm, r_pulley, l0, r0 [m]
inline constexpr NumericRange kDampingNsPerM{0.0, 1e6};              ///< b [N s/m]
inline constexpr NumericRange kTorqueNm{0.0, 1e6};                   ///< Coulomb torque tau_c [N m] (X30)
inline constexpr NumericRange kGravity{0.0, 100.0};                  ///< g [m/s^2]
inline constexpr NumericRange kPressurePa{0.0, 1e8, true};           ///< P_sys, pressures [Pa] (0, 100 MPa]
inline constexpr NumericRange kGain{0.0, 1e7};                       ///< K_P [N/rad], K_I [N/(rad s)], K_D [N s/rad]
inline constexpr NumericRange kModelScale{0.0, 10.0, true};          ///< s_F, s_eps, c_SF [-]
inline constexpr NumericRange kSampleTimeS{0.0, 1.0, true};          ///< Ts [s]
inline constexpr NumericRange kDurationS{0.0, 1e5, true};            ///< lift duration [s]
inline constexpr NumericRange kHoldS{0.0, 1e5};                      ///< hold before / after [s]
inline constexpr NumericRange kAngleDeg{-90.0, 90.0, true, true};    ///< arm angles [deg]
inline constexpr NumericRange kRangeDeg{0.0, 180.0, true, true};     ///< lift range [deg]
inline constexpr NumericRange kForceN{0.0, 1e7};                     ///< a force to invert [N]
inline constexpr NumericRange kObjectiveWeight{0.0, 1e6};            ///< tuning objective weights [-]
inline constexpr NumericRange kValveTimeS{0.0, 10.0, true};          ///< valve time constant tau_v [s] (X8)
inline constexpr NumericRange kSonicConductance{0.0, 1e-4, true};    ///< ISO 6358 C [m^3/(s Pa)] (X9)
inline constexpr NumericRange kCriticalRatio{0.0, 1.0, true, true};  ///< ISO 6358 b_c [-] (X9)
inline constexpr NumericRange kClosingBandPa{0.0, 1e6, true};        ///< ISO 6358 dP_band [Pa] (X10)
}  // namespace ranges

/// The lift needs at least this many controller samples (Ts <= duration / this).
inline constexpr double kMinSamplesPerLift = 10.0;

/// Parses `text` as a plain decimal number ("12", "-0.5", "1e-3", "+2"; not "0x10",
/// " 5", "1,5", "inf", "nan"). Subnormal values such as 1e-320 are accepted; a
/// value outside the range of a double (1e999) is refused. Throws InputError
/// "`name`: ..." with the (escaped) text.
double ParseDecimalNumber(std::string_view text, std::string_view name);

/// Parses a plain decimal integer in [lo, hi] ("7", "-1"; not "0x10", "010", "1e3", "7.0").
long long ParseDecimalInteger(std::string_view text, std::string_view name, long long lo, long long hi);

/// Empty when `text` is a plain decimal number (finite, in range), else the reason.
std::string DecimalNumberProblem(std::string_view text, double* value = nullptr);
/// Empty when `text` is a plain decimal integer (fits a long long), else the reason.
std::string DecimalIntegerProblem(std::string_view text, long long* value = nullptr);

/// Throws InputError "`name`: must be RANGE, got X" unless range.Contains(x) (and x is finite).
void RequireInRange(double x, const NumericRange& range, std::string_view name);

}  // namespace famvr
