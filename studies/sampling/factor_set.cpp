#include "studies/sampling/factor_set.h"

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_path.h"

namespace famvr {

std::vector<std::string> FactorSet::fields() const {
  std::vector<std::string> names;
  for (const Factor& f : factors) names.push_back(f.field);
  return names;
}

std::vector<std::string> FactorSet::columns() const {
  std::vector<std::string> names;
  for (const Factor& f : factors) {
    if (f.distribution.columns.empty()) names.push_back(f.field);
    for (const std::string& c : f.distribution.columns) names.push_back(f.field + "." + c);
  }
  return names;
}

std::vector<nlohmann::json> FactorSet::Values(const std::vector<double>& unit_row) const {
  std::vector<nlohmann::json> values;
  values.reserve(factors.size());
  for (const Factor& f : factors) {
    nlohmann::json v = f.distribution.value(unit_row.data() + f.first_column);
    if (f.distribution.columns.empty()) {
      values.push_back(std::move(v));
    } else {
      for (nlohmann::json& x : v) values.push_back(std::move(x));
    }
  }
  return values;
}

bool FactorSet::AllBounded() const {
  for (const Factor& f : factors) {
    if (!f.distribution.bounded) return false;
  }
  return true;
}

nlohmann::json FactorSet::Spec() const {
  nlohmann::json spec = nlohmann::json::object();
  for (const Factor& f : factors) spec[f.field] = f.distribution.spec;
  return spec;
}

FactorSet MakeFactorSet(std::vector<Factor> factors) {
  FactorSet set;
  set.factors = std::move(factors);
  for (Factor& f : set.factors) {
    f.first_column = set.unit_dimension;
    set.unit_dimension += f.distribution.dimension;
  }
  return set;
}

FactorSet ParseFactorSet(const nlohmann::json& factors, const std::string& file, const std::string& path,
                         const DistributionContext& context) {
  const FieldReader reader(factors, file, path);
  if (factors.empty()) throw InputError(file + ": field \"" + path + "\": expected at least one factor, got {}");
  std::vector<Factor> list;
  for (const auto& item : factors.items()) {
    const std::string where = reader.FieldPath(item.key());
    try {
      SplitJsonPath(item.key());
    } catch (const InputError& e) {
      reader.Fail(item.key(), e.what());
    }
    if (!item.value().is_object()) {
      reader.Fail(item.key(),
                  "expected a distribution object such as {\"dist\": \"uniform\", \"a\": 0, \"b\": 1}, got " +
                      JsonValueText(item.value()));
    }
    list.push_back({item.key(), ParseDistribution(item.value(), file, where, context), 0});
  }
  return MakeFactorSet(std::move(list));
}

}  // namespace famvr
