#pragma once
// Distributions of uncertain study inputs (docs/model.md section 14): any numeric
// study field may be given one instead of a value,
//
//   {"dist": "uniform", "a": 0.85, "b": 1.15}        {"dist": "loguniform", "a": 1e-3, "b": 1e-1}
//   {"dist": "normal", "mu": 1, "sigma": 0.05}        {"dist": "truncnormal", "mu": 1, "sigma": 0.1, "a": 0.8,
//   "b": 1.2}
//   {"dist": "lognormal", "mu": 0, "sigma": 0.1}      {"dist": "discrete", "values": [1, 2, 3], "weights": [1, 1, 2]}
//
// A distribution maps points of the unit cube (a design: Sobol', Saltelli, Morris,
// LHS or random, see the other files of this room) to field values by its inverse
// CDF, so every design serves every distribution. A distribution may take several
// unit coordinates (a group, such as the `fit` draw of X11, which counts as one
// factor for the estimators).
//
// Adding a distribution type: write its parser (a DistributionParser) and add one
// line to the table in distribution.cpp.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/io/json_fields.h"

namespace famvr {

struct FactorDistribution {
  std::string type;     ///< "uniform", "normal", ...
  nlohmann::json spec;  ///< the object as given (recorded in outputs)
  int dimension = 1;    ///< unit-cube coordinates one draw takes (> 1: a group)
  bool bounded = true;  ///< finite support (Morris screening needs it)
  /// The field value at unit coordinates unit[0 .. dimension-1], each in [0, 1]
  /// (0 and 1 are nudged inside for unbounded tails). Pure and thread-safe.
  std::function<nlohmann::json(const double* unit)> value;
  /// Values that a study must accept for this field (the ends of the support,
  /// the median): the study checks its factors with them before any run.
  std::vector<nlohmann::json> check_values;
};

/// Parses one distribution object; `reader` names the file and the object's path.
using DistributionParser = FactorDistribution (*)(const FieldReader& reader);

/// Parses {"dist": TYPE, ...}; every error names the field (e.g.
/// `gsa.factors.controller.s_eps.b`) and the value. `path` is the object's dotted path.
FactorDistribution ParseDistribution(const nlohmann::json& spec, const std::string& file, const std::string& path);

/// The names of the known distribution types, in the table's order.
std::vector<std::string> DistributionTypeNames();

/// Standard normal quantile Phi^-1(u) for u in (0, 1) (Boost.Math), u clamped
/// into [2^-60, 1 - 2^-53] so that the ends of a design stay finite.
double StandardNormalQuantile(double u);

}  // namespace famvr
