#include "studies/sampling/distribution.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <filesystem>
#include <span>
#include <utility>

#include "base/input_error.h"
#include "studies/io/number_format.h"
#include "studies/sampling/fit_distribution.h"

namespace famvr {

namespace {

using nlohmann::json;

constexpr double kTinyUnit = 0x1.0p-60;

/// Keys the distribution may have besides "dist".
void AllowKeys(const FieldReader& r, std::initializer_list<std::string_view> keys) {
  for (const auto& item : r.json().items()) {
    if (item.key() == "dist") continue;
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) {
      std::string list;
      for (std::string_view k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      r.Fail(item.key(),
             "unknown key for a \"" + r.json()["dist"].get<std::string>() + "\" distribution (expected " + list + ")");
    }
  }
}

/// b of [a, b]: finite and > a.
double UpperBound(const FieldReader& r, double a) {
  const double b = r.Number("b");
  if (!(b > a)) r.Fail("b", "must be > a (" + FormatNumber(a) + "), got " + JsonValueText(r.Get("b")));
  return b;
}

double Sigma(const FieldReader& r) {
  const double sigma = r.Number("sigma");
  if (!(sigma > 0.0)) r.Fail("sigma", "must be > 0, got " + JsonValueText(r.Get("sigma")));
  return sigma;
}

FactorDistribution Make(const FieldReader& r, bool bounded, std::function<double(double)> quantile) {
  FactorDistribution d;
  d.type = r.json()["dist"].get<std::string>();
  d.spec = r.json();
  d.bounded = bounded;
  d.value = [quantile](const double* unit) { return json(quantile(unit[0])); };
  d.quantile = quantile;
  const double lo = bounded ? 0.0 : 1e-6;
  for (double u : {lo, 0.5, 1.0 - lo}) d.check_values.push_back(quantile(u));
  return d;
}

/// uniform [a, b]: a + u (b - a).
FactorDistribution ParseUniform(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"a", "b"});
  const double a = r.Number("a");
  const double b = UpperBound(r, a);
  return Make(r, true, [a, b](double u) { return u >= 1.0 ? b : a + u * (b - a); });
}

/// loguniform [a, b], a > 0: exp(ln a + u (ln b - ln a)).
FactorDistribution ParseLogUniform(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"a", "b"});
  const double a = r.PositiveNumber("a");
  const double b = UpperBound(r, a);
  const double la = std::log(a), lb = std::log(b);
  return Make(r, true, [a, b, la, lb](double u) {
    if (u <= 0.0) return a;
    if (u >= 1.0) return b;
    return std::exp(la + u * (lb - la));
  });
}

/// normal (mu, sigma): mu + sigma Phi^-1(u).
FactorDistribution ParseNormal(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"mu", "sigma"});
  const double mu = r.Number("mu");
  const double sigma = Sigma(r);
  return Make(r, false, [mu, sigma](double u) { return mu + sigma * StandardNormalQuantile(u); });
}

/// truncnormal (mu, sigma) on [a, b]: mu + sigma Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))),
/// alpha = (a - mu) / sigma, beta = (b - mu) / sigma; clamped into [a, b] against rounding.
FactorDistribution ParseTruncNormal(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"mu", "sigma", "a", "b"});
  const double mu = r.Number("mu");
  const double sigma = Sigma(r);
  const double a = r.Number("a");
  const double b = UpperBound(r, a);
  const boost::math::normal standard;
  const double pa = boost::math::cdf(standard, (a - mu) / sigma);
  const double pb = boost::math::cdf(standard, (b - mu) / sigma);
  if (!(pb - pa > 1e-12)) {
    r.Fail("a", "the interval [" + FormatNumber(a) + ", " + FormatNumber(b) +
                    "] holds no probability of normal(mu, sigma); put it within a few sigma of mu");
  }
  return Make(r, true, [mu, sigma, a, b, pa, pb](double u) {
    if (u <= 0.0) return a;
    if (u >= 1.0) return b;
    return std::clamp(mu + sigma * StandardNormalQuantile(pa + u * (pb - pa)), a, b);
  });
}

/// lognormal: mu, sigma of ln x; exp(mu + sigma Phi^-1(u)).
FactorDistribution ParseLogNormal(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"mu", "sigma"});
  const double mu = r.Number("mu");
  const double sigma = Sigma(r);
  return Make(r, false, [mu, sigma](double u) { return std::exp(mu + sigma * StandardNormalQuantile(u)); });
}

/// discrete values (numbers or strings) with optional weights: the first value
/// whose cumulative probability exceeds u.
FactorDistribution ParseDiscrete(const FieldReader& r, const DistributionContext&) {
  AllowKeys(r, {"values", "weights"});
  const json& values = r.Get("values");
  if (!values.is_array() || values.empty()) {
    r.Fail("values", "expected a non-empty array, got " + JsonValueText(values));
  }
  for (size_t i = 0; i < values.size(); ++i) {
    const json& v = values[i];
    const bool ok = v.is_string() || v.is_boolean() || (v.is_number() && std::isfinite(v.get<double>()));
    if (!ok) {
      r.Fail("values[" + std::to_string(i) + "]", "expected a finite number or a string, got " + JsonValueText(v));
    }
  }
  std::vector<double> weights(values.size(), 1.0);
  if (r.Has("weights")) {
    weights = r.NumberArray("weights");
    if (weights.size() != values.size()) {
      r.Fail("weights", "expected " + std::to_string(values.size()) + " weights (one per value), got " +
                            std::to_string(weights.size()));
    }
    for (size_t i = 0; i < weights.size(); ++i) {
      if (!(weights[i] > 0.0)) {
        r.Fail("weights[" + std::to_string(i) + "]", "must be > 0, got " + FormatNumber(weights[i]));
      }
    }
  }
  std::vector<double> cumulative(weights.size());
  double total = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) cumulative[i] = (total += weights[i]);
  for (double& c : cumulative) c /= total;
  cumulative.back() = 1.0;
  FactorDistribution d;
  d.type = "discrete";
  d.spec = r.json();
  d.bounded = true;
  d.value = [values, cumulative](const double* unit) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), unit[0]);
    const size_t i = std::min<size_t>(it - cumulative.begin(), values.size() - 1);
    return values[i];
  };
  d.check_values.assign(values.begin(), values.end());
  return d;
}

/// fit (docs/model.md section 14, X11): the plant's actuator drawn from famvr fit's coefficient
/// covariance, one group factor of d = FitDistribution::dimension() unit coordinates mapped by
/// Phi^-1 to z and by FitDistribution::FromUnit to mu + D L z (rejected draws redrawn from the
/// coordinates' bits). The value is the accepted z (columns z1 ... zd). "fit" holds the file's
/// contents (LoadGsaStudy puts them there, so DIR/study.json is self-contained); without it,
/// "file" is read relative to the study file.
FactorDistribution ParseFit(const FieldReader& r, const DistributionContext& context) {
  AllowKeys(r, {"file", "fit"});
  if (context.actuator == nullptr) {
    r.Fail("dist", "\"fit\" draws the plant's actuator: only the factor \"actuator\" of a gsa study can have it");
  }
  nlohmann::json contents;
  std::string name;
  if (r.Has("fit")) {
    contents = r.Get("fit");
    if (!contents.is_object()) r.Fail("fit", "expected the fit file's object, got " + JsonValueText(contents));
    name = r.Has("file") ? r.String("file") : r.FieldPath("fit");
  } else if (r.Has("file")) {
    const std::filesystem::path file(r.String("file"));
    name = file.is_absolute() ? file.string()
                              : (std::filesystem::path(r.file()).parent_path() / file).lexically_normal().string();
    try {
      contents = ReadJsonFile(name);
    } catch (const InputError& e) {
      r.Fail("file", e.what());
    }
  } else {
    r.Fail("file", "missing: the famvr fit file (with covariance) to draw from, relative to the study file");
  }
  auto fit = std::make_shared<const FitDistribution>(FitDistribution::Parse(contents, name, *context.actuator));
  FactorDistribution d;
  d.type = "fit";
  d.spec = r.json();
  d.bounded = false;
  d.dimension = fit->dimension();
  if (d.dimension < 1) r.Fail("fit", "the fit " + name + " has no coefficient with positive variance: nothing to draw");
  for (int i = 1; i <= d.dimension; ++i) {
    std::string column = "z";  // (two steps: GCC 12 warns falsely on "z" + to_string)
    column += std::to_string(i);
    d.columns.push_back(column);
  }
  d.value = [fit](const double* unit) {
    const FitDistribution::UnitDraw draw =
        fit->FromUnit(std::span<const double>(unit, static_cast<size_t>(fit->dimension())));
    return json(draw.z);
  };
  d.fit = std::move(fit);
  return d;
}

struct DistributionType {
  const char* name;
  DistributionParser parse;
};

/// The one table of distribution types.
constexpr DistributionType kTypes[] = {
    {"uniform", ParseUniform},
    {"loguniform", ParseLogUniform},
    {"normal", ParseNormal},
    {"truncnormal", ParseTruncNormal},
    {"lognormal", ParseLogNormal},
    {"discrete", ParseDiscrete},
    {"fit", ParseFit},
};

}  // namespace

double StandardNormalQuantile(double u) {
  static const boost::math::normal standard;
  return boost::math::quantile(standard, std::clamp(u, kTinyUnit, 1.0 - 0x1.0p-53));
}

std::vector<std::string> DistributionTypeNames() {
  std::vector<std::string> names;
  for (const DistributionType& t : kTypes) names.push_back(t.name);
  return names;
}

FactorDistribution ParseDistribution(const json& spec, const std::string& file, const std::string& path,
                                     const DistributionContext& context) {
  const FieldReader r(spec, file, path);
  const json& type = r.Get("dist");
  std::string names;
  for (const std::string& n : DistributionTypeNames()) names += (names.empty() ? "" : ", ") + n;
  if (!type.is_string()) r.Fail("dist", "expected a distribution name (" + names + "), got " + JsonValueText(type));
  for (const DistributionType& t : kTypes) {
    if (type.get<std::string>() == t.name) return t.parse(r, context);
  }
  r.Fail("dist", "unknown distribution " + JsonValueText(type) + " (expected one of " + names + ")");
}

}  // namespace famvr
