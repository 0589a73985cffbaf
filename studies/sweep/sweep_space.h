#pragma once
// The parameter space of a sweep study (issue 6): the study's "space" object
// turned into an ordered list of points, each a value for every swept field.
//
//   "space": {"grid": [{"field": "trajectory.duration_s", "from": 0.1, "to": 10, "count": 25, "spacing": "log"},
//                      {"field": "scheme", "values": ["batch", "orderly", "semu"]}]}
//   "space": {"lhs": {"samples": 200, "seed": 7,
//                     "ranges": [{"field": "controller.c_SF", "from": 1, "to": 1.3}, ...]}}
//   "space": {"points": [{"scheme": "batch", "controller.c_SF": 1.1}, ...]}
//
// Order of the points ("the space's order", also the order of the result table):
// - grid: row-major, the FIRST grid dimension varies SLOWEST and the last fastest
//   (nested loops in the order listed, like itertools.product);
// - lhs: sample 0 ... samples-1;
// - points: as listed. Points name their fields as object keys, so the columns of
//   a points space are the field paths in alphabetical order.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace famvr {

enum class SweepSpaceKind { kGrid, kLatinHypercube, kPoints };

struct SweepSpace {
  SweepSpaceKind kind = SweepSpaceKind::kPoints;
  std::vector<std::string> fields;                  ///< swept fields (dotted paths), the table's leading columns
  std::vector<std::vector<nlohmann::json>> points;  ///< points[i][j]: value of fields[j] at point i
  std::vector<size_t> shape;                        ///< grid: values per dimension; otherwise {points.size()}

  size_t size() const { return points.size(); }
};

/// The largest number of points a space may have (a bigger study is split into several).
inline constexpr size_t kMaxSweepPoints = 10'000'000;

/// Validates one swept field: throws InputError when setting `field` to `value`
/// in the study gives an invalid study (unknown field, value out of range, ...).
/// The sweep command parses the modified study with ParseSimulationConfig.
using SweepFieldCheck = std::function<void(const std::string& field, const nlohmann::json& value)>;

/// Parses and validates a "space" object. `file` names the study in messages;
/// every error names the space field (e.g. `space.grid[1].count`) and its value.
/// `check` (may be empty) is called for every listed value and for the from/to
/// ends of every range; its InputError is re-thrown naming the space entry.
/// `prefix` is the space's own dotted path in messages ("tune.training" for a tuning study).
SweepSpace ParseSweepSpace(const nlohmann::json& space, const std::string& file, const SweepFieldCheck& check,
                           const std::string& prefix = "space");

/// `count` values from `from` to `to` (both included, exactly), equally spaced.
std::vector<double> LinearSpacedValues(double from, double to, int count);
/// `count` values equally spaced in log10 from `from` to `to` (both > 0, included
/// exactly): 10^(log10 from + i / (count - 1) (log10 to - log10 from)).
std::vector<double> LogSpacedValues(double from, double to, int count);

/// Latin hypercube on the unit cube: result[i][j] in [0, 1) is sample i of
/// dimension j; each dimension has exactly one sample in every stratum
/// [k / samples, (k + 1) / samples). Deterministic from `seed` on every platform:
/// it uses only the raw 64-bit output of std::mt19937_64 (fully specified by the
/// C++ standard), not the implementation-defined std distributions. Per
/// dimension: a Fisher-Yates shuffle of the strata (unbiased bounded integers by
/// rejection), then one uniform offset per sample (top 53 bits of one draw).
std::vector<std::vector<double>> LatinHypercubeUnitSamples(int samples, int dimensions, uint64_t seed);

/// Text of a swept value for tables and messages: numbers by FormatNumber
/// (integers as integers), strings unquoted, booleans true/false.
std::string SweepValueText(const nlohmann::json& value);

}  // namespace famvr
