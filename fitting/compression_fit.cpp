#include "fitting/compression_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "base/csv.h"
#include "base/input_error.h"
#include "fitting/quantiles.h"
#include "fitting/synthetic_characterization.h"

namespace famvr {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Pa per unit of a pressure column name, or 0 when it is not one.
double PressureUnitPa(const std::string& name) {
  const std::string n = Lower(name);
  if (n == "pressure_pa") return 1.0;
  if (n == "pressure_kpa") return 1e3;
  if (n == "pressure_bar") return 1e5;
  if (n == "pressure_psi") return 6894.757293168361;
  return 0.0;
}

double Cell(const CsvRecord& record, int column, const std::string& name, const std::string& source) {
  const std::string& text = record.cells[column];
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw InputError(source + ": line " + std::to_string(record.line) + ": column \"" + name +
                     "\": not a finite number: \"" + text + "\"");
  }
  return v;
}

/// The compression delta = eps - eps_fit(P) of X25 (eps_fit = 0 at P = 0).
double CompressionOf(const Actuator& actuator, const CompressionPoint& p) {
  return actuator.Compression(p.pressure_pa, p.strain);
}

// Solver units: k1 in N per unit strain per 100 kPa (all four parameters of order 1-100).
constexpr double kK1Scale = 1e-5;

struct CompressionResidual {
  double pressure_pa, compression, force_n;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    // F = -R(P, delta) (X25): residual F_i + R(P_i, delta_i)
    residual[0] = T(force_n) + ResistiveForceOf(x[0], x[1] * kK1Scale, x[2], x[3], T(pressure_pa), T(compression));
    return true;
  }
};

}  // namespace

std::vector<CompressionPoint> ParseCompressionCsv(std::string_view text, const std::string& source) {
  const std::vector<CsvRecord> records = ParseCsvRecords(text, source);
  if (records.empty()) throw InputError(source + ": no header (pressure_kPa, strain, force_N)");
  const CsvRecord& header = records[0];
  int pressure = -1, strain = -1, force = -1;
  double unit = 0.0;
  std::string pressure_name;
  for (int c = 0; c < static_cast<int>(header.cells.size()); ++c) {
    const std::string& name = header.cells[c];
    if (const double u = PressureUnitPa(name); u > 0.0) {
      if (pressure >= 0) throw InputError(source + ": line " + std::to_string(header.line) + ": two pressure columns");
      pressure = c;
      unit = u;
      pressure_name = name;
    } else if (Lower(name) == "strain") {
      strain = c;
    } else if (Lower(name) == "force_n") {
      force = c;
    } else {
      throw InputError(source + ": line " + std::to_string(header.line) + ": unknown column \"" + name +
                       "\" (known: pressure_Pa, pressure_kPa, pressure_bar, pressure_psi, strain, force_N)");
    }
  }
  if (pressure < 0 || strain < 0 || force < 0) {
    throw InputError(source + ": line " + std::to_string(header.line) +
                     ": a compression test needs the columns pressure_<unit>, strain and force_N");
  }
  std::vector<CompressionPoint> points;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const CsvRecord& r = records[i];
    if (r.cells.size() != header.cells.size()) {
      throw InputError(source + ": line " + std::to_string(r.line) + ": expected " +
                       std::to_string(header.cells.size()) + " cells, got " + std::to_string(r.cells.size()));
    }
    CompressionPoint p;
    p.line = r.line;
    p.pressure_pa = Cell(r, pressure, pressure_name, source) * unit;
    p.strain = Cell(r, strain, "strain", source);
    p.force_n = Cell(r, force, "force_N", source);
    if (p.pressure_pa < 0.0) {
      throw InputError(source + ": line " + std::to_string(r.line) + ": column \"" + pressure_name +
                       "\": negative pressure " + r.cells[pressure]);
    }
    if (!(p.strain > -1.0 && p.strain < 1.0)) {
      throw InputError(source + ": line " + std::to_string(r.line) + ": column \"strain\": " + r.cells[strain] +
                       " is outside (-1, 1)");
    }
    if (!(p.force_n < 0.0)) {
      throw InputError(source + ": line " + std::to_string(r.line) + ": column \"force_N\": " + r.cells[force] +
                       " is not negative (a compressed MU pushes back, docs/model.md section 17)");
    }
    points.push_back(p);
  }
  return points;
}

std::vector<CompressionPoint> ReadCompressionCsv(const std::string& path) {
  return ParseCompressionCsv(ReadCsvFile(path), path);
}

std::string CompressionCsvText(const std::vector<CompressionPoint>& points, const std::vector<std::string>& comment) {
  std::ostringstream out;
  out.precision(17);
  for (const std::string& line : comment) out << "# " << line << "\n";
  out << "pressure_kPa,strain,force_N\n";
  for (const CompressionPoint& p : points) out << p.pressure_pa / 1e3 << "," << p.strain << "," << p.force_n << "\n";
  return out.str();
}

CompressionFit FitCompression(const std::vector<CompressionPoint>& points, const Actuator& actuator,
                              const std::string& source, double confidence) {
  const int n = static_cast<int>(points.size());
  if (n < 6) throw InputError(source + ": " + std::to_string(n) + " compression points; the fit needs at least 6");
  std::vector<double> compression(n);
  double max_compression = 0.0, p_min = points[0].pressure_pa, p_max = points[0].pressure_pa;
  for (int i = 0; i < n; ++i) {
    compression[i] = CompressionOf(actuator, points[i]);
    if (!(compression[i] > 0.0)) {
      std::ostringstream m;
      m << source << ": line " << points[i].line << ": strain " << points[i].strain << " at "
        << points[i].pressure_pa / 1e3
        << " kPa is not past the free strain eps_fit = " << points[i].strain - compression[i]
        << " (a compression test needs delta = eps - eps_fit(P) > 0)";
      throw InputError(m.str());
    }
    max_compression = std::max(max_compression, compression[i]);
    p_min = std::min(p_min, points[i].pressure_pa);
    p_max = std::max(p_max, points[i].pressure_pa);
  }
  if (!(p_max > p_min)) throw InputError(source + ": every compression test is at one pressure: k_1 is not identified");

  // Start: linear least squares in (k0, k1, kc) for each candidate delta_c (X26 is linear in them).
  std::array<double, 4> x{};
  double best_ssr = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 24; ++j) {
    const double delta_c = std::min(max_compression * (j + 1) / 25.0, 0.999);
    Eigen::MatrixXd a(n, 3);
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) {
      const double before = std::min(compression[i], delta_c), after = std::max(compression[i] - delta_c, 0.0);
      a(i, 0) = before;
      a(i, 1) = points[i].pressure_pa * kK1Scale * before;
      a(i, 2) = after;
      y(i) = -points[i].force_n;
    }
    Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
    c = c.cwiseMax(0.0);
    const double ssr = (a * c - y).squaredNorm();
    if (ssr < best_ssr) {
      best_ssr = ssr;
      x = {c(0), c(1), delta_c, c(2)};
    }
  }

  ceres::Problem problem;
  for (int i = 0; i < n; ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CompressionResidual, 1, 4>(
                                 new CompressionResidual{points[i].pressure_pa, compression[i], points[i].force_n}),
                             nullptr, x.data());
  }
  for (int k : {0, 1, 3}) problem.SetParameterLowerBound(x.data(), k, 0.0);
  problem.SetParameterLowerBound(x.data(), 2, 1e-9);
  problem.SetParameterUpperBound(x.data(), 2, 1.0 - 1e-9);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  CompressionFit fit;
  fit.confidence = confidence;
  fit.n = n;
  fit.parameters = {x[0], x[1] * kK1Scale, x[2], x[3]};
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.solver_report = summary.BriefReport();
  double ssr = 0.0;
  for (int i = 0; i < n; ++i) {
    const double model = -ResistiveForce(fit.parameters, points[i].pressure_pa, compression[i]);
    fit.residuals.push_back(points[i].force_n - model);
    ssr += fit.residuals.back() * fit.residuals.back();
  }
  fit.rmse = std::sqrt(ssr / n);
  fit.sigma = std::sqrt(ssr / (n - 4));
  if (!(x[2] < max_compression)) {
    throw InputError(source + ": no compression test lies beyond the fitted collapse delta_c = " +
                     std::to_string(x[2]) + ": k_c is not identified (test larger compressions)");
  }
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> c = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>::Zero();
  if (covariance.Compute(blocks, &problem)) covariance.GetCovarianceBlock(x.data(), x.data(), c.data());
  const Eigen::Vector4d scale(1.0, kK1Scale, 1.0, 1.0);
  fit.covariance = fit.sigma * fit.sigma * scale.asDiagonal() * Eigen::Matrix4d(c) * scale.asDiagonal();
  const double t = StudentTQuantile(0.5 * (1.0 + confidence), n - 4);
  for (int k = 0; k < 4; ++k) {
    fit.standard_error[k] = std::sqrt(std::max(fit.covariance(k, k), 0.0));
    fit.half_width[k] = t * fit.standard_error[k];
  }
  return fit;
}

std::vector<CompressionPoint> SynthesizeCompression(const Actuator& truth, const CompressionSynthesisOptions& o) {
  if (!truth.resistive()) throw InputError("synthetic compression tests need an actuator with a \"resistive\" block");
  GaussianGenerator rng(o.seed);
  std::vector<CompressionPoint> points;
  for (double p : o.pressures_pa) {
    const double free_strain = p > 0.0 ? truth.FreeStrain(p) : 0.0;
    for (double delta : o.compressions) {
      for (int r = 0; r < o.repeats; ++r) {
        CompressionPoint point;
        point.pressure_pa = p;
        point.strain = free_strain + delta;
        point.force_n = -ResistiveForce(truth.resistive_parameters(), p, delta) + o.force_sigma_n * rng.Normal();
        if (point.force_n >= 0.0) point.force_n = -1e-12;  // a measured push is negative
        points.push_back(point);
      }
    }
  }
  return points;
}

}  // namespace famvr
