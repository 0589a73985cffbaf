#pragma once
// The parameter space of a sweep study (issue 6): the study's "space" object
// turned into an ordered list of points, each a value for every swept field.
//
//   "space": {"grid": [{"field": "trajectory.duration_s", "from": 0.1, "to": 10, "count": 25, "spacing": "log"},
//                      {"field": "scheme", "values": ["batch", "orderly", "semu"]}]}
//   "space": {"lhs": {"samples": 200, "seed": 7,
//                     "ranges": [{"field": "controller.c_SF", "from": 1, "to": 1.3}, ...]}}
//   "space": {"points": [{"scheme": "batch", "controller.c_SF": 1.1}, ...]}
//   "space": {"points_file": "design.csv"}   (a design CSV, studies/sampling/design_csv.h:
//            header = field paths; the path is relative to the study file's folder)
//
// Order of the points ("the space's order", also the order of the result table):
// - grid: row-major, the FIRST grid dimension varies SLOWEST and the last fastest
//   (nested loops in the order listed, like itertools.product);
// - lhs: sample 0 ... samples-1;
// - points: as listed. Points name their fields as object keys, so the columns of
//   a points space are the field paths in alphabetical order;
// - points_file: the file's rows, its columns in the header's order.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/sampling/unit_design.h"

namespace famvr {

enum class SweepSpaceKind { kGrid, kLatinHypercube, kPoints };

struct SweepSpace {
  SweepSpaceKind kind = SweepSpaceKind::kPoints;
  std::vector<std::string> fields;                  ///< swept fields (dotted paths), the table's leading columns
  std::vector<std::vector<nlohmann::json>> points;  ///< points[i][j]: value of fields[j] at point i
  std::vector<size_t> shape;                        ///< grid: values per dimension; otherwise {points.size()}
  /// points_file: "fnv1a64:..." of the file's contents, so a run's identity
  /// (resume, merge) changes with the design and not only with its name; "" otherwise.
  std::string source_digest;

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

// LatinHypercubeUnitSamples lives in the sampling layer (studies/sampling/unit_design.h).

/// Text of a swept value for tables and messages: numbers by FormatNumber
/// (integers as integers), strings unquoted, booleans true/false.
std::string SweepValueText(const nlohmann::json& value);

}  // namespace famvr
