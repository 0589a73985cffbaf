#pragma once
// Distributions of uncertain study inputs (docs/model.md section 14): any numeric
// study field may be given one instead of a value,
//
//   {"dist": "uniform", "a": 0.85, "b": 1.15}        {"dist": "loguniform", "a": 1e-3, "b": 1e-1}
//   {"dist": "normal", "mu": 1, "sigma": 0.05}        {"dist": "truncnormal", "mu": 1, "sigma": 0.1, "a": 0.8,
//   "b": 1.2}
//   {"dist": "lognormal", "mu": 0, "sigma": 0.1}      {"dist": "discrete", "values": [1, 2, 3], "weights": [1, 1, 2]}
//   {"dist": "fit", "file": "fit.json"}               (the plant's actuator: famvr fit's output with covariance, X11)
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
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/io/json_fields.h"

namespace famvr {

class FitDistribution;
struct ActuatorData;

struct FactorDistribution {
  std::string type;     ///< "uniform", "normal", ...
  nlohmann::json spec;  ///< the object as given (recorded in outputs)
  int dimension = 1;    ///< unit-cube coordinates one draw takes (> 1: a group)
  bool bounded = true;  ///< finite support (Morris screening needs it)
  /// The field value at unit coordinates unit[0 .. dimension-1], each in [0, 1]
  /// (0 and 1 are nudged inside for unbounded tails). Pure and thread-safe.
  std::function<nlohmann::json(const double* unit)> value;
  /// The same as a double (the inverse CDF) for a numeric one-coordinate distribution, else
  /// empty; `value` is json(quantile(u)). Lets test-function studies skip the json cells.
  std::function<double(double u)> quantile;
  /// Values that a study must accept for this field (the ends of the support,
  /// the median): the study checks its factors with them before any run.
  std::vector<nlohmann::json> check_values;
  /// Table columns of a value that is an array (field + "." + name each, e.g. the `fit` draw's
  /// standard normals actuator.z1 ... actuator.zd); empty: one column named by the field.
  std::vector<std::string> columns;
  /// The `fit` distribution behind the factor (X11), else null: its value is the accepted z.
  std::shared_ptr<const FitDistribution> fit;
};

/// What a distribution may need from the study besides its own object: the study's
/// actuator (the frame of a `fit` draw's geometry and pressure range). Null: not available.
struct DistributionContext {
  const ActuatorData* actuator = nullptr;
};

/// Parses one distribution object; `reader` names the file and the object's path.
using DistributionParser = FactorDistribution (*)(const FieldReader& reader, const DistributionContext& context);

/// Parses {"dist": TYPE, ...}; every error names the field (e.g.
/// `gsa.factors.controller.s_eps.b`) and the value. `path` is the object's dotted path.
FactorDistribution ParseDistribution(const nlohmann::json& spec, const std::string& file, const std::string& path,
                                     const DistributionContext& context = {});

/// The names of the known distribution types, in the table's order.
std::vector<std::string> DistributionTypeNames();

/// Standard normal quantile Phi^-1(u) for u in (0, 1) (Boost.Math), u clamped
/// into [2^-60, 1 - 2^-53] so that the ends of a design stay finite.
double StandardNormalQuantile(double u);

}  // namespace famvr
