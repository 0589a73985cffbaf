#pragma once
// The uncertain inputs of a study: study fields (dotted paths) with a
// distribution each (distribution.h), and the map from a row of the unit cube
// to their values. A factor with a group distribution (dimension > 1) takes
// several consecutive unit columns and counts as one factor (docs/model.md X12).
//
//   "factors": {"controller.s_eps": {"dist": "uniform", "a": 0.85, "b": 1.15}, ...}
//
// Order: the factors in the order of the object's keys (nlohmann sorts them
// alphabetically), or as given to MakeFactorSet.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/sampling/distribution.h"

namespace famvr {

struct Factor {
  std::string field;  ///< dotted study path, or a test function's x1 ... xd
  FactorDistribution distribution;
  int first_column = 0;  ///< its first column of the unit cube
};

struct FactorSet {
  std::vector<Factor> factors;
  int unit_dimension = 0;  ///< total unit columns

  size_t size() const { return factors.size(); }
  std::vector<std::string> fields() const;
  /// The table columns: a factor's field, or field.name for each of its `columns`.
  std::vector<std::string> columns() const;
  /// The factors' values at one unit row (unit_dimension coordinates in [0, 1]), one per
  /// column (an array value spread over its factor's columns).
  std::vector<nlohmann::json> Values(const std::vector<double>& unit_row) const;
  /// True when every factor has a bounded support.
  bool AllBounded() const;
  /// {"field": spec, ...} as given.
  nlohmann::json Spec() const;
};

/// Parses a "factors" object (at least one factor); `path` is its dotted path in messages.
FactorSet ParseFactorSet(const nlohmann::json& factors, const std::string& file, const std::string& path,
                         const DistributionContext& context = {});
/// The factors in the given order (columns assigned in that order).
FactorSet MakeFactorSet(std::vector<Factor> factors);

}  // namespace famvr
