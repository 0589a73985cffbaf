#include "studies/sampling/fit_distribution.h"

#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <bit>
#include <boost/random/chi_squared_distribution.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/sampling/distribution.h"
#include "studies/sampling/splitmix64.h"

namespace famvr {

namespace {

constexpr int kMaxDimension = 2 * FitCurve::kMaxCoefficients;
constexpr long kMaxConsecutiveRejections = 10000;
constexpr int kRangeGrid = 4096;  // as ValidateFitIncreasing (studies/io/actuator_file.cpp)

/// SplitMix64 finalizer: decorrelates the per-draw seeds of consecutive indices.
std::uint64_t Mix(std::uint64_t x) { return SplitMix64(x); }

/// The distribution of one curve: the free coefficients (positive variance), their standard
/// deviations and the Cholesky factor of their correlation matrix (X11).
FitCurveDistribution MakeCurveDistribution(const std::string& name, const FitCurve& mean,
                                           const Eigen::MatrixXd& covariance, const std::string& where) {
  const int n = mean.size();
  if (covariance.rows() != n || covariance.cols() != n) {
    throw InputError(where + ": field \"" + name + ".covariance\": expected " + std::to_string(n) + " x " +
                     std::to_string(n) + " (one row per coefficient), got " + std::to_string(covariance.rows()) +
                     " x " + std::to_string(covariance.cols()));
  }
  FitCurveDistribution d;
  d.name = name;
  d.mean = mean;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      const double c = covariance(i, k);
      if (!std::isfinite(c) || std::abs(c - covariance(k, i)) > 1e-8 * (std::abs(c) + std::abs(covariance(k, i)))) {
        throw InputError(where + ": field \"" + name + ".covariance\" must be a finite symmetric matrix (entry [" +
                         std::to_string(i) + "][" + std::to_string(k) + "])");
      }
    }
    if (covariance(i, i) < 0.0) {
      throw InputError(where + ": field \"" + name + ".covariance\": negative variance on the diagonal, entry [" +
                       std::to_string(i) + "][" + std::to_string(i) + "]");
    }
    if (covariance(i, i) > 0.0) d.free_index.push_back(i);
  }
  const int m = static_cast<int>(d.free_index.size());
  d.standard_deviation.resize(m);
  Eigen::MatrixXd correlation(m, m);
  for (int i = 0; i < m; ++i) d.standard_deviation(i) = std::sqrt(covariance(d.free_index[i], d.free_index[i]));
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < m; ++k) {
      correlation(i, k) =
          covariance(d.free_index[i], d.free_index[k]) / (d.standard_deviation(i) * d.standard_deviation(k));
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(correlation);
  if (llt.info() == Eigen::Success) {
    d.cholesky = llt.matrixL();
    return d;
  }
  // Positive semi-definite to round-off (e.g. a nearly collinear fit): a square root through the
  // symmetric eigen-decomposition with the round-off eigenvalues set to 0. Clearly indefinite: error.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(correlation);
  const Eigen::VectorXd lambda = eigen.eigenvalues();
  if (lambda.minCoeff() < -1e-9 * std::max(1.0, lambda.maxCoeff())) {
    std::ostringstream m_text;
    m_text << where << ": field \"" << name << ".covariance\" is not positive semi-definite (correlation eigenvalue "
           << lambda.minCoeff() << ")";
    throw InputError(m_text.str());
  }
  d.cholesky = eigen.eigenvectors() * lambda.cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return d;
}

Eigen::MatrixXd ReadCovariance(const FieldReader& curve) {
  if (!curve.Has("covariance")) {
    curve.Fail("covariance",
               "missing: the fit's coefficient covariance is needed to sample it (write the file with famvr fit)");
  }
  const nlohmann::json& rows = curve.Get("covariance");  // shape and numbers checked by ParseFitCurve
  Eigen::MatrixXd c(rows.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t k = 0; k < rows[i].size() && k < rows.size(); ++k) c(i, k) = rows[i][k].get<double>();
  }
  return c;
}

/// c = mu + D L z over the free coefficients of one curve; z advances by the curve's dimension.
std::optional<FitCurve> CurveFromNormals(const FitCurveDistribution& d, const double* z) {
  const int m = static_cast<int>(d.free_index.size());
  std::array<double, FitCurve::kMaxCoefficients> c{};
  const std::span<const double> mu = d.mean.coefficients();
  for (size_t i = 0; i < mu.size(); ++i) c[i] = mu[i];
  for (int i = 0; i < m; ++i) {
    double lz = 0.0;
    for (int k = 0; k < m; ++k) lz += d.cholesky(i, k) * z[k];  // L lower (LLT) or full (eigen fallback)
    c[d.free_index[i]] += d.standard_deviation(i) * lz;
  }
  if (d.mean.model() == FitModel::kLogarithmic) {
    if (!(c[1] > 0.0) || !std::isfinite(c[0])) return std::nullopt;
    return FitCurve::Logarithmic(c[0], c[1]);
  }
  return FitCurve::Polynomial(std::span<const double>(c.data(), mu.size()));
}

/// The covariance must describe a fit, not a guess: the standard deviation of the curve at every
/// pressure of a grid over (0, p_max] (first order in the coefficients, exact for polynomials),
/// sqrt(sum_i (f(mu + h D L e_i) - f(mu))^2) / h, must stay below the nominal curve's full scale
/// max |f| there; beyond it the draws are not physical fits (issue 29: a covariance x 1e300 gave
/// plants of 1e150 N that left the simulation's domain).
void ValidateCovarianceScale(const FitCurveDistribution& d, double p_max_pa, const std::string& where) {
  const int m = static_cast<int>(d.free_index.size());
  if (m == 0) return;
  constexpr int kGrid = 64;
  constexpr double kStep = 1e-3;
  double full_scale = 0.0;
  for (int k = 1; k <= kGrid; ++k) full_scale = std::max(full_scale, std::abs(d.mean(p_max_pa * k / kGrid)));
  std::vector<double> z(static_cast<size_t>(m), 0.0);
  std::vector<std::optional<FitCurve>> perturbed;
  for (int i = 0; i < m; ++i) {
    z.assign(static_cast<size_t>(m), 0.0);
    z[i] = kStep;
    perturbed.push_back(CurveFromNormals(d, z.data()));
  }
  for (int k = 1; k <= kGrid; ++k) {
    const double p = p_max_pa * k / kGrid;
    const double f = d.mean(p);
    double variance = 0.0;
    for (const std::optional<FitCurve>& c : perturbed) {
      const double delta = c ? ((*c)(p)-f) / kStep : std::numeric_limits<double>::infinity();
      variance += delta * delta;
    }
    const double sd = std::sqrt(variance);
    if (!(sd <= full_scale)) {
      std::ostringstream m_text;
      m_text << where << ": field \"" << d.name << ".covariance\": the fit's standard deviation at " << p / 1e3
             << " kPa is " << sd << (d.name == "blocked_force" ? " N" : "") << ", above the curve's full scale "
             << full_scale << (d.name == "blocked_force" ? " N" : "") << " on (0, " << p_max_pa / 1e3
             << "] kPa: its draws would not be physical fits (is the covariance scaled or in other units?)";
      throw InputError(m_text.str());
    }
  }
}

}  // namespace

std::string FitDrawStats::Warning(const std::string& fit_file) const {
  if (!(rejection_rate() > 0.5)) return "";
  std::ostringstream s;
  s << "warning: " << rejected << " of " << (accepted + rejected) << " draws (" << 100.0 * rejection_rate()
    << " %) from the fit " << fit_file
    << " were rejected (fits not positive and increasing on the pressure range): the fit's uncertainty is large "
       "for its model; the accepted draws are a truncated normal";
  return s.str();
}

bool FitIncreasingOnRange(const FitCurve& fit, double p_max_pa, double upper_bound) {
  double previous = fit(0.0);
  for (int i = 1; i <= kRangeGrid; ++i) {
    const double y = fit(p_max_pa * i / kRangeGrid);
    if (!(std::isfinite(y) && y > 0.0 && y > previous && y < upper_bound)) return false;
    previous = y;
  }
  return std::isfinite(previous);
}

FitDistribution FitDistribution::FromCurves(const std::string& name, const ActuatorData& base,
                                            const FitCurve& blocked_force, const Eigen::MatrixXd& force_covariance,
                                            const FitCurve& free_strain, const Eigen::MatrixXd& strain_covariance) {
  FitDistribution d;
  d.file_ = name;
  d.nominal_ = base;
  d.nominal_.actuator = Actuator(base.actuator.geometry(), blocked_force, free_strain);
  d.blocked_force_ = MakeCurveDistribution("blocked_force", blocked_force, force_covariance, name);
  d.free_strain_ = MakeCurveDistribution("free_strain", free_strain, strain_covariance, name);
  if (d.dimension() > kMaxDimension) throw InputError(name + ": too many fit coefficients");
  ValidateCovarianceScale(d.blocked_force_, base.pressure_max_pa, name);
  ValidateCovarianceScale(d.free_strain_, base.pressure_max_pa, name);
  return d;
}

FitDistribution FitDistribution::Parse(const nlohmann::json& fit, const std::string& fit_file,
                                       const ActuatorData& base) {
  const FieldReader top(fit, fit_file);
  ActuatorData frame = base;
  if (top.Has("l0_m")) {
    frame = ParseActuatorJson(fit, fit_file);  // a complete actuator file: its geometry and range
  }
  FitCurve curves[2];
  Eigen::MatrixXd covariances[2];
  const char* names[2] = {"blocked_force", "free_strain"};
  const char* symbols[2] = {"F_fit", "eps_fit"};
  for (int c = 0; c < 2; ++c) {
    if (!top.Has(names[c])) {
      top.Fail(names[c], "missing: the fit file must hold both fits (blocked_force and free_strain) with covariance");
    }
    const FieldReader curve = top.Object(names[c]);
    curves[c] = ParseFitCurve(curve);
    covariances[c] = ReadCovariance(curve);
    ValidateFitIncreasing(curves[c], frame.pressure_max_pa, c == 0 ? std::numeric_limits<double>::infinity() : 1.0, top,
                          names[c], symbols[c]);
  }
  FitDistribution d = FromCurves(fit_file, frame, curves[0], covariances[0], curves[1], covariances[1]);
  if (top.Has("name") && fit.at("name").is_string()) d.nominal_.name = fit.at("name").get<std::string>();
  d.nominal_.source = "nominal fit of " + fit_file;
  return d;
}

FitDistribution FitDistribution::Load(const std::string& fit_file, const ActuatorData& base) {
  return Parse(ReadJsonFile(fit_file), fit_file, base);
}

int FitDistribution::dimension() const {
  return static_cast<int>(blocked_force_.free_index.size() + free_strain_.free_index.size());
}

std::optional<Actuator> FitDistribution::FromStandardNormals(std::span<const double> z) const {
  if (static_cast<int>(z.size()) != dimension()) {
    throw std::invalid_argument("FitDistribution: expected " + std::to_string(dimension()) + " standard normals");
  }
  const std::optional<FitCurve> force = CurveFromNormals(blocked_force_, z.data());
  const std::optional<FitCurve> strain = CurveFromNormals(free_strain_, z.data() + blocked_force_.free_index.size());
  if (!force || !strain) return std::nullopt;
  const double p_max = nominal_.pressure_max_pa;
  if (!FitIncreasingOnRange(*force, p_max, std::numeric_limits<double>::infinity())) return std::nullopt;
  if (!FitIncreasingOnRange(*strain, p_max, 1.0)) return std::nullopt;
  return Actuator(nominal_.actuator.geometry(), *force, *strain);
}

void FitDistribution::set_degrees_of_freedom(int blocked_force_dof, int free_strain_dof) {
  if (blocked_force_dof < 0 || free_strain_dof < 0) throw std::invalid_argument("degrees of freedom must be >= 0");
  dof_[0] = blocked_force_dof;
  dof_[1] = free_strain_dof;
}

Actuator FitDistribution::Draw(std::uint64_t seed, std::uint64_t index, long* rejected) const {
  boost::random::mt19937_64 engine(Mix(Mix(seed) ^ index));
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::array<double, kMaxDimension> z{};
  const int d = dimension();
  const int force_d = static_cast<int>(blocked_force_.free_index.size());
  for (long attempt = 0; attempt < kMaxConsecutiveRejections; ++attempt) {
    for (int i = 0; i < d; ++i) z[i] = normal(engine);
    // X24: z / sqrt(chi^2_nu / nu) per curve (after the normals, so nu = 0 leaves the normal draws unchanged).
    for (int c = 0; c < 2; ++c) {
      if (dof_[c] <= 0) continue;
      boost::random::chi_squared_distribution<double> chi2(static_cast<double>(dof_[c]));
      const double scale = 1.0 / std::sqrt(chi2(engine) / static_cast<double>(dof_[c]));
      for (int i = c == 0 ? 0 : force_d; i < (c == 0 ? force_d : d); ++i) z[i] *= scale;
    }
    std::optional<Actuator> a = FromStandardNormals(std::span<const double>(z.data(), static_cast<size_t>(d)));
    if (a) return *a;
    if (rejected != nullptr) ++*rejected;
  }
  throw InputError(file_ + ": " + std::to_string(kMaxConsecutiveRejections) + " consecutive draws of the fit (draw " +
                   std::to_string(index) +
                   ") were rejected (not positive and increasing on the pressure range); the fit's covariance is too "
                   "large for its model");
}

FitDistribution::UnitDraw FitDistribution::FromUnit(std::span<const double> unit) const {
  const int d = dimension();
  if (static_cast<int>(unit.size()) != d) {
    throw std::invalid_argument("FitDistribution: expected " + std::to_string(d) + " unit coordinates");
  }
  UnitDraw draw;
  draw.z.resize(static_cast<size_t>(d));
  for (int i = 0; i < d; ++i) draw.z[i] = StandardNormalQuantile(unit[i]);
  std::optional<Actuator> a = FromStandardNormals(draw.z);
  if (!a) {
    std::uint64_t key = 0x6A09E667F3BCC909ull;  // the redraw's seed: the coordinates' bits
    for (double u : unit) key = Mix(key ^ std::bit_cast<std::uint64_t>(u));
    boost::random::mt19937_64 engine(key);
    boost::random::normal_distribution<double> normal(0.0, 1.0);
    while (!a) {
      if (++draw.rejected >= kMaxConsecutiveRejections) {
        throw InputError(file_ + ": " + std::to_string(kMaxConsecutiveRejections) +
                         " consecutive draws of the fit were rejected (not positive and increasing on the pressure "
                         "range); the fit's covariance is too large for its model");
      }
      for (int i = 0; i < d; ++i) draw.z[i] = normal(engine);
      a = FromStandardNormals(draw.z);
    }
  }
  draw.actuator = *a;
  return draw;
}

double BytesPerDraw() { return static_cast<double>(sizeof(Actuator) + sizeof(long)); }

void RefuseUnaffordableDraws(const std::string& what, long draws, double extra_bytes_per_draw) {
  const double per_draw = BytesPerDraw() + extra_bytes_per_draw;
  if (static_cast<double>(draws) * per_draw <= kMaxDrawMemoryBytes) return;
  std::ostringstream m;
  m << what << " " << draws << " would need about " << static_cast<double>(draws) * per_draw / 1e9
    << " GB of memory for the draws (" << per_draw << " bytes each); at most "
    << static_cast<long>(kMaxDrawMemoryBytes / per_draw) << " draws (" << kMaxDrawMemoryBytes / 1e9 << " GB)";
  throw InputError(m.str());
}

nlohmann::ordered_json FitDrawShift::ToJson() const {
  return {{"definition",
           "X11: mean over the accepted draws against the nominal fit at P_sys; a shift of several standard errors "
           "is caused by the rejection of unphysical draws (a truncated normal)"},
          {"pressure_Pa", pressure_pa},
          {"nominal_F_fit_N", nominal_force_n},
          {"mean_F_fit_N", mean_force_n},
          {"F_fit_shift_N", force_shift_n()},
          {"F_fit_standard_error_N", force_standard_error_n},
          {"nominal_eps_fit", nominal_strain},
          {"mean_eps_fit", mean_strain},
          {"eps_fit_shift", strain_shift()},
          {"eps_fit_standard_error", strain_standard_error}};
}

FitDrawShift DrawShift(const Actuator& nominal, const std::vector<Actuator>& draws, double pressure_pa) {
  FitDrawShift s;
  s.pressure_pa = pressure_pa;
  s.nominal_force_n = nominal.BlockedForce(pressure_pa);
  s.nominal_strain = nominal.FreeStrain(pressure_pa);
  const double n = static_cast<double>(draws.size());
  if (draws.empty()) return s;
  double f = 0.0, e = 0.0;
  for (const Actuator& a : draws) {
    f += a.BlockedForce(pressure_pa);
    e += a.FreeStrain(pressure_pa);
  }
  s.mean_force_n = f / n;
  s.mean_strain = e / n;
  double vf = 0.0, ve = 0.0;
  for (const Actuator& a : draws) {
    vf += (a.BlockedForce(pressure_pa) - s.mean_force_n) * (a.BlockedForce(pressure_pa) - s.mean_force_n);
    ve += (a.FreeStrain(pressure_pa) - s.mean_strain) * (a.FreeStrain(pressure_pa) - s.mean_strain);
  }
  if (draws.size() > 1) {
    s.force_standard_error_n = std::sqrt(vf / (n - 1.0) / n);
    s.strain_standard_error = std::sqrt(ve / (n - 1.0) / n);
  }
  return s;
}

std::vector<Actuator> FitDistribution::DrawMany(std::uint64_t seed, long count, int threads,
                                                FitDrawStats* stats) const {
  if (count <= 0) throw InputError("draws must be >= 1, got " + std::to_string(count));
  RefuseUnaffordableDraws("draws", count);
  std::vector<Actuator> draws(static_cast<size_t>(count));
  std::vector<long> rejected(static_cast<size_t>(count), 0);
  std::exception_ptr failure;
  const int thread_count = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 16) num_threads(thread_count)
  for (long i = 0; i < count; ++i) {
    try {
      draws[i] = Draw(seed, static_cast<std::uint64_t>(i), &rejected[i]);
    } catch (...) {
#pragma omp critical(famvr_fit_draw_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (stats != nullptr) {
    stats->accepted = count;
    stats->rejected = 0;
    for (long r : rejected) stats->rejected += r;
  }
  return draws;
}

}  // namespace famvr
