// famvr fit: F_fit(P) and eps_fit(P) from characterization data (docs/model.md section 11,
// use 1), with covariance and 95 % bands of the curves and of kappa_F (E13), kappa_eps (E14).

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "fitting/actuator_fit.h"
#include "fitting/characterization_csv.h"
#include "fitting/compression_fit.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/atomic_file.h"
#include "studies/io/input_file.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"

namespace famvr::commands {

namespace {

constexpr int kCurveGridPoints = 51;

/// FIT.json -> FIT.<suffix>; other names get the suffix appended.
std::string SiblingPath(const std::string& out, const std::string& suffix) {
  const std::string ext = ".json";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
    return out.substr(0, out.size() - ext.size()) + "." + suffix;
  }
  return out + "." + suffix;
}

nlohmann::json FitObject(const CurveFit& fit) {
  nlohmann::json j = FitCurveToJson(fit.curve);
  nlohmann::json covariance = nlohmann::json::array();
  for (int i = 0; i < fit.covariance.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < fit.covariance.cols(); ++k) row.push_back(fit.covariance(i, k));
    covariance.push_back(row);
  }
  j["covariance"] = covariance;
  j["rmse"] = fit.rmse;
  j["r2"] = fit.r2;
  j["n"] = fit.n;
  j["pressure_range_Pa"] = {fit.pressure_min_pa, fit.pressure_max_pa};
  return j;
}

std::string Kpa(double p) { return FormatNumber(p / 1e3) + " kPa"; }

std::string CurvesCsv(const FitSummary& summary, const ActuatorGeometry& geometry) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto* fit : {&summary.blocked_force, &summary.free_strain}) {
    if (!fit->has_value()) continue;
    lo = std::min(lo, (*fit)->pressure_min_pa);
    hi = std::max(hi, (*fit)->pressure_max_pa);
  }
  std::string out = "pressure_kPa";
  if (summary.blocked_force) {
    out += ",blocked_force_N,blocked_force_lo_N,blocked_force_hi_N,kappa_F,kappa_F_lo,kappa_F_hi";
  }
  if (summary.free_strain) out += ",free_strain,free_strain_lo,free_strain_hi,kappa_eps,kappa_eps_lo,kappa_eps_hi";
  out += "\n";
  // kappa_F and kappa_eps are defined for P > 0: a grid from P = 0 starts one step in.
  const bool from_zero = !(lo > 0.0);
  for (int i = 0; i < kCurveGridPoints; ++i) {
    const double p = from_zero ? hi * (i + 1) / kCurveGridPoints : lo + (hi - lo) * i / (kCurveGridPoints - 1);
    out += FormatNumber(p / 1e3);
    const auto add = [&out](const BandPoint& b) {
      out += "," + FormatNumber(b.value) + "," + FormatNumber(b.lower()) + "," + FormatNumber(b.upper());
    };
    if (summary.blocked_force) {
      add(summary.blocked_force->Band(p));
      add(KappaFBand(geometry, *summary.blocked_force, p));
    }
    if (summary.free_strain) {
      add(summary.free_strain->Band(p));
      add(KappaEpsBand(geometry, *summary.free_strain, p));
    }
    out += "\n";
  }
  return out;
}

std::string ResidualsCsv(const FitSummary& summary) {
  std::string out = "curve,line,pressure_kPa,measured,fitted,residual\n";
  for (const auto* fit : {&summary.blocked_force, &summary.free_strain}) {
    if (!fit->has_value()) continue;
    const CurveFit& f = **fit;
    for (size_t i = 0; i < f.data.size(); ++i) {
      out += f.name + "," + std::to_string(f.data[i].line) + "," + FormatNumber(f.data[i].pressure_pa / 1e3) + "," +
             FormatNumber(f.data[i].value) + "," + FormatNumber(f.curve(f.data[i].pressure_pa)) + "," +
             FormatNumber(f.residuals[i]) + "\n";
    }
  }
  return out;
}

}  // namespace

nlohmann::json RunFit(const FitCommandOptions& o, OutputFolder& folder) {
  FitOptions options;
  options.force_order = o.force_order;
  options.strain_order = o.strain_order;
  options.strain_model = o.strain_model == "log" ? FitModel::kLogarithmic : FitModel::kPolynomial;
  options.with_constant = o.with_constant;
  options.loss = o.loss == "huber" ? FitLoss::kHuber : o.loss == "cauchy" ? FitLoss::kCauchy : FitLoss::kNone;
  if (o.loss_scale) {
    if (options.loss == FitLoss::kNone) throw InputError("--loss-scale needs --loss huber or --loss cauchy");
    options.loss_scale = *o.loss_scale;
  }

  if (o.data_file.empty() && !o.compression_file) throw InputError("give --data (and/or --compression)");
  if (o.data_file.empty() && !o.actuator_file) {
    throw InputError(
        "--compression without --data needs --actuator: the free-strain fit the compression is measured from");
  }
  std::optional<ActuatorData> base;
  if (o.actuator_file) base = LoadActuatorFile(*o.actuator_file);
  const ActuatorGeometry geometry =
      base ? base->actuator.geometry() : LoadActuatorFile(DefaultActuatorFile()).actuator.geometry();
  FitSummary summary;
  if (!o.data_file.empty()) {
    RequireRegularFile(o.data_file, "--data");
    const CharacterizationData data = ReadCharacterizationCsv(o.data_file);
    for (const std::string& w : data.warnings) std::cerr << "famvr: warning: " << w << "\n";
    summary = FitCharacterization(data, options);
  }

  std::string description = "famvr fit of " + (o.data_file.empty() ? *o.compression_file : o.data_file);
  if (summary.blocked_force) description += "; blocked force: polynomial order " + std::to_string(o.force_order);
  if (summary.free_strain) {
    description += "; free strain: " + (options.strain_model == FitModel::kLogarithmic
                                            ? std::string("log")
                                            : "polynomial order " + std::to_string(o.strain_order));
  }
  description += std::string("; ") + (o.with_constant ? "with constant" : "through the origin") + "; loss " + o.loss;

  nlohmann::json out;
  if (base) {
    ActuatorData refit = *base;
    refit.name = base->name + " (refit)";
    refit.source = description + "; geometry and pressure range from " + *o.actuator_file;
    refit.actuator = Actuator(base->actuator.geometry(),
                              summary.blocked_force ? summary.blocked_force->curve : base->actuator.blocked_force_fit(),
                              summary.free_strain ? summary.free_strain->curve : base->actuator.free_strain_fit());
    if (base->actuator.resistive())
      refit.actuator = refit.actuator.WithResistance(base->actuator.resistive_parameters());
    out = ActuatorToJson(refit);
    for (const auto* fit : {&summary.blocked_force, &summary.free_strain}) {
      if (!fit->has_value()) continue;
      const CurveFit& f = **fit;
      if (base->pressure_max_pa > f.pressure_max_pa) {
        summary.warnings.push_back(f.name + ": used up to " + Kpa(base->pressure_max_pa) + " (" + *o.actuator_file +
                                   "), beyond the data range " + Kpa(f.pressure_min_pa) + " to " +
                                   Kpa(f.pressure_max_pa));
      }
      if (f.with_constant && base->pressure_min_pa < f.pressure_min_pa) {
        summary.warnings.push_back(f.name + ": used from " + Kpa(base->pressure_min_pa) +
                                   ", below the data range starting at " + Kpa(f.pressure_min_pa));
      }
      out[f.name] = FitObject(f);
    }
    // The file must work with every other command: load it back before writing.
    try {
      ParseActuatorJson(out, o.out_file);
    } catch (const InputError& e) {
      throw InputError(std::string("the fit does not make a valid actuator over ") + *o.actuator_file +
                       "'s pressure range: " + e.what());
    }
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    out["source"] = description;
    for (const auto* fit : {&summary.blocked_force, &summary.free_strain}) {
      if (!fit->has_value()) continue;
      out[(*fit)->name] = FitObject(**fit);
      lo = std::min(lo, (*fit)->pressure_min_pa);
      hi = std::max(hi, (*fit)->pressure_max_pa);
    }
    out["pressure_range_Pa"] = {lo, hi};
  }

  // Section 17: the resistive block from compression tests, given this run's free-strain fit
  // (--data) or --actuator's.
  std::optional<CompressionFit> compression;
  if (o.compression_file) {
    RequireRegularFile(*o.compression_file, "--compression");
    FitCurve free_strain = summary.free_strain ? summary.free_strain->curve : FitCurve();
    if (!summary.free_strain) {
      if (!base) throw InputError("--compression needs a free-strain fit: give --data with free_strain, or --actuator");
      free_strain = base->actuator.free_strain_fit();
    }
    const Actuator with_fit(geometry, FitCurve(), free_strain);
    compression = FitCompression(ReadCompressionCsv(*o.compression_file), with_fit, *o.compression_file);
    const CompressionFit& c = *compression;
    nlohmann::json r = ResistiveToJson(c.parameters);
    nlohmann::json covariance = nlohmann::json::array();
    for (int i = 0; i < 4; ++i)
      covariance.push_back({c.covariance(i, 0), c.covariance(i, 1), c.covariance(i, 2), c.covariance(i, 3)});
    r["covariance"] = covariance;  // of (k0_N, k1_N_per_Pa, delta_c, kc_N)
    r["standard_error"] = c.standard_error;
    r["interval_half_width"] = c.half_width;
    r["confidence"] = c.confidence;
    r["rmse_N"] = c.rmse;
    r["sigma_N"] = c.sigma;
    r["n"] = c.n;
    out["resistive"] = r;
    if (!c.converged) summary.warnings.push_back("compression fit: " + c.solver_report);
    if (base) ParseActuatorJson(out, o.out_file);  // still a valid actuator file
  }

  out["provenance"] = Provenance({{"force_order", o.force_order},
                                  {"strain_order", o.strain_order},
                                  {"strain_model", o.strain_model},
                                  {"loss", o.loss},
                                  {"loss_scale", o.loss_scale ? nlohmann::json(*o.loss_scale) : nlohmann::json()},
                                  {"with_constant", o.with_constant},
                                  {"base_actuator", base ? ActuatorToJson(*base) : nlohmann::json()}},
                                 [&] {
                                   nlohmann::json files = nlohmann::json::object();
                                   if (!o.data_file.empty()) files["--data"] = ProvenanceTextFile(o.data_file);
                                   if (o.actuator_file)
                                     files["--actuator"] = ProvenanceJsonFile(*o.actuator_file, ActuatorToJson(*base));
                                   if (o.compression_file)
                                     files["--compression"] = ProvenanceTextFile(*o.compression_file);
                                   return files;
                                 }());
  const std::string curves_file = SiblingPath(o.out_file, "curves.csv");
  const std::string residuals_file = SiblingPath(o.out_file, "residuals.csv");
  const std::string curves = CurvesCsv(summary, geometry);
  const std::string residuals = ResidualsCsv(summary);
  folder.WriteFile(o.out_file, out.dump(2) + "\n");
  folder.WriteFile(curves_file, curves);
  folder.WriteFile(residuals_file, residuals);
  std::string compression_residuals_file;
  if (compression) {
    compression_residuals_file = SiblingPath(o.out_file, "compression_residuals.csv");
    const std::vector<CompressionPoint> points = ReadCompressionCsv(*o.compression_file);
    std::string csv = "line,pressure_kPa,strain,measured_N,fitted_N,residual_N\n";
    for (size_t i = 0; i < points.size(); ++i) {
      csv += std::to_string(points[i].line) + "," + FormatNumber(points[i].pressure_pa / 1e3) + "," +
             FormatNumber(points[i].strain) + "," + FormatNumber(points[i].force_n) + "," +
             FormatNumber(points[i].force_n - compression->residuals[i]) + "," +
             FormatNumber(compression->residuals[i]) + "\n";
    }
    folder.WriteFile(compression_residuals_file, csv);
  }
  std::cerr << summary.BriefReport() << "famvr fit: wrote " << o.out_file << ", " << curves_file << ", "
            << residuals_file << "\n";
  nlohmann::json printed = {{"json", o.out_file}, {"curves_csv", curves_file}, {"residuals_csv", residuals_file}};
  if (compression) {
    printed["compression_residuals_csv"] = compression_residuals_file;
    printed["resistive"] = ResistiveToJson(compression->parameters);
    printed["resistive"]["rmse_N"] = compression->rmse;
  }
  for (const auto* fit : {&summary.blocked_force, &summary.free_strain}) {
    if (fit->has_value()) printed[(*fit)->name] = {{"rmse", (*fit)->rmse}, {"r2", (*fit)->r2}, {"n", (*fit)->n}};
  }
  return printed;
}

const Command<FitCommandOptions>& FitCommand() {
  using O = FitCommandOptions;
  const NumericRange order{1, FitCurve::kMaxCoefficients - 1};
  static const Command<O> command{
      {.name = "fit",
       .python = "fit",
       .description =
           "Fit the blocked force F_fit(P) and free strain eps_fit(P) (docs/model.md section 3) to lab data with\n"
           "Ceres; writes FIT.json (fits, covariance, RMSE, R^2), FIT.curves.csv (curves, kappa_F, kappa_eps\n"
           "and their 95 % bands) and FIT.residuals.csv; a brief report goes to stderr."},
      {
          {{.flag = "--data",
            .python = "data",
            .help = "characterization CSV: pressure_kPa|pressure_Pa|pressure_bar, blocked_force_N and/or free_strain",
            .path = true},
           &O::data_file},
          {{.flag = "--compression",
            .python = "compression",
            .help = "compression tests of fixed-end MUs (pressure_Pa|kPa|bar|psi, strain, force_N < 0): fit the "
                    "resistive block k0, k1, delta_c, kc (docs/model.md section 17) given the free strain of --data "
                    "or --actuator; writes FIT.compression_residuals.csv",
            .path = true},
           &O::compression_file},
          OutRow(&O::out_file, "output FIT.json (FIT.curves.csv, FIT.residuals.csv next to it)"),
          {{.flag = "--actuator",
            .python = "actuator",
            .help = "BASE.json: write a complete actuator file with BASE's geometry and the new fits",
            .path = true},
           &O::actuator_file},
          {{.flag = "--force-order",
            .python = "force_order",
            .help = "polynomial order of the blocked force",
            .range = order},
           &O::force_order},
          {{.flag = "--strain-order",
            .python = "strain_order",
            .help = "polynomial order of the free strain",
            .range = order},
           &O::strain_order},
          {{.flag = "--strain-model",
            .python = "strain_model",
            .help = "free-strain model: polynomial, or log: c1 ln(1 + P / c2)",
            .choices = {"polynomial", "log"}},
           &O::strain_model},
          {{.flag = "--loss",
            .python = "loss",
            .help = "robust loss: none, huber, cauchy",
            .choices = {"none", "huber", "cauchy"}},
           &O::loss},
          {{.flag = "--loss-scale",
            .python = "loss_scale",
            .help = "robust loss scale in noise standard deviations (1.4826 MAD of the plain fit's residuals); "
                    "default 1.345 (huber), 2.385 (cauchy)",
            .unit = "-",
            .range = NumericRange{0.0, 1e300, true}},
           &O::loss_scale},
          {{.flag = "--with-constant",
            .python = "with_constant",
            .help = "polynomials get a constant term (default: through the origin)"},
           &O::with_constant},
      }};
  return command;
}

CommandEntry FitEntry() {
  return MakeEntry<FitCommandOptions>(FitCommand(), [](const FitCommandOptions& o, const RunContext& c) {
    FitCommandOptions named = o;
    if (named.out_file.empty() && c.in_memory) named.out_file = "fit.json";  // kept in memory under this name
    return RunInFolder(o.out_file, c, false, [&](OutputFolder& f) { return RunFit(named, f); });
  });
}

}  // namespace famvr::commands
