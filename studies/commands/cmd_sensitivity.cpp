// famvr sensitivity: force sensitivities E33-E38 and bundle pressure sensitivities
// E29-E32 (docs/model.md sections 6 and 8), each by closed form, ceres::Jet automatic
// differentiation and central finite differences; one point or a (P, eps) grid.

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "core/recruitment.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/study_output.h"
#include "studies/io/actuator_file.h"
#include "studies/io/provenance.h"
#include "studies/maps/sensitivity.h"

namespace famvr::commands {

namespace {

/// Points of a sensitivity grid at most (about 1.5 GB of results and output).
constexpr double kMaxSensitivityGridPoints = 1e6;

nlohmann::json Estimates(const DerivativeEstimates& d) {
  return {{"analytic", d.analytic}, {"autodiff", d.autodiff}, {"finite_difference", d.finite_difference}};
}

nlohmann::json FieldUnits() {
  return {{"dF_dkappa_F", "N"},
          {"dF_dkappa_eps", "N"},
          {"dF_dF_fit", "N/N"},
          {"dF_deps_fit", "N"},
          {"dF_dP", "N/Pa"},
          {"bundle.dF_dP_act", "N/Pa"},
          {"bundle.dF_dP_sys", "N/Pa"},
          {"ratio_eps_to_F_10pct", "-"},
          {"max_relative_disagreement", "-"}};
}

nlohmann::json SummaryJson(const SensitivitySummary& s) {
  return {{"pressure_Pa", s.pressure_pa},
          {"strain", s.strain},
          {"force_N", s.force_n},
          {"blocked_force_fit_N", s.blocked_force_n},
          {"free_strain_fit", s.free_strain},
          {"kappa_F", s.kappa_F},
          {"kappa_eps", s.kappa_eps},
          {"dF_dkappa_F", Estimates(s.dF_dkappa_F)},
          {"dF_dkappa_eps", Estimates(s.dF_dkappa_eps)},
          {"dF_dF_fit", Estimates(s.dF_dF_fit)},
          {"dF_deps_fit", Estimates(s.dF_deps_fit)},
          {"dF_dP", Estimates(s.dF_dP)},
          {"bundle",
           {{"batch", {{"dF_dP_act", Estimates(s.batch.dF_dP_act)}, {"dF_dP_sys", Estimates(s.batch.dF_dP_sys)}}},
            {"orderly", {{"dF_dP_act", Estimates(s.orderly.dF_dP_act)}, {"dF_dP_sys", Estimates(s.orderly.dF_dP_sys)}}},
            {"units", s.units},
            {"psys_Pa", s.supply_pressure_pa}}},
          {"ratio_eps_to_F_10pct", s.ratio_eps_to_F_10pct},
          {"max_relative_disagreement", s.max_relative_disagreement}};
}

void AppendEstimatesHeader(std::ostringstream& csv, const std::string& name) {
  csv << "," << name << "_analytic," << name << "_autodiff," << name << "_finite_difference";
}
void AppendEstimates(std::ostringstream& csv, const DerivativeEstimates& d) {
  csv << "," << CsvNumber(d.analytic) << "," << CsvNumber(d.autodiff) << "," << CsvNumber(d.finite_difference);
}

}  // namespace

nlohmann::json RunSensitivity(const SensitivityCliOptions& o, OutputFolder& folder) {
  const ActuatorData data = LoadActuatorFile(o.actuator_file);
  const double p_sys = o.psys_kPa * 1e3;
  ValidateSupplyPressure(data, p_sys, "--psys-kPa");
  SensitivityOptions point;
  point.supply_pressure_pa = p_sys;
  point.units = o.units;
  point.fd_relative_step = o.fd_step;
  nlohmann::json inputs = {{"actuator", ActuatorInputJson(o.actuator_file, data)},
                           {"psys_Pa", p_sys},
                           {"units", o.units},
                           {"fd_relative_step", o.fd_step}};

  if (!o.grid) {
    if (!o.out_dir.empty()) throw InputError("--out needs --grid (a single point prints JSON to stdout)");
    if (!o.pressure_kPa || !o.strain) throw InputError("give --pressure-kPa and --strain (or --grid --out DIR)");
    const double p = *o.pressure_kPa * 1e3;
    if (!InSensitivityDomain(data.actuator, p, *o.strain, p_sys)) {
      std::ostringstream m;
      m << "--pressure-kPa " << *o.pressure_kPa << " --strain " << *o.strain
        << ": outside the sensitivity domain 0 < P <= P_sys (" << o.psys_kPa
        << " kPa), 0 <= eps < eps_fit(P) = " << data.actuator.FreeStrain(p) << " (the FAM is buckled or extended)";
      throw InputError(m.str());
    }
    const SensitivitySummary summary = ComputeSensitivities(data.actuator, p, *o.strain, point);
    if (std::isnan(summary.max_relative_disagreement)) {
      std::ostringstream m;
      m << "--pressure-kPa " << *o.pressure_kPa << " --strain " << *o.strain
        << ": the derivatives are not finite there (the pressure is too close to 0 for the force model's "
           "kappa_F, kappa_eps); choose a larger pressure";
      throw InputError(m.str());
    }
    nlohmann::json j = SummaryJson(summary);
    j["field_units"] = FieldUnits();
    j["inputs"] = inputs;
    return j;
  }

  if (o.out_dir.empty() && !folder.in_memory()) throw InputError("--grid needs --out DIR");
  if (o.pressure_kPa || o.strain)
    throw InputError("--grid spans its own pressures and strains; drop --pressure-kPa/--strain");
  SensitivityGridOptions grid;
  grid.point = point;
  grid.pressure_min_pa = o.p_min_kPa * 1e3;
  grid.pressure_max_pa = o.p_max_kPa ? *o.p_max_kPa * 1e3 : p_sys;
  if (!(grid.pressure_max_pa <= p_sys)) throw InputError("--p-max-kPa must not exceed --psys-kPa");
  if (!(grid.pressure_max_pa >= grid.pressure_min_pa)) throw InputError("--p-max-kPa must be >= --p-min-kPa");
  const double grid_points = static_cast<double>(o.pressure_points) * o.strain_points;
  if (grid_points > kMaxSensitivityGridPoints) {
    // Each point is kept (SensitivitySummary) and written as a CSV row (~600 bytes) and JSON.
    std::ostringstream m;
    m << "--pressure-points " << o.pressure_points << " x --strain-points " << o.strain_points << " = " << grid_points
      << " grid points would need about " << grid_points * (sizeof(SensitivitySummary) + 1200.0) / 1e9
      << " GB; at most " << kMaxSensitivityGridPoints << " points";
    throw InputError(m.str());
  }
  grid.pressure_points = o.pressure_points;
  grid.strain_points = o.strain_points;
  const SensitivityGridResult result = ComputeSensitivityGrid(data.actuator, grid);
  if (std::isnan(result.max_relative_disagreement)) {
    std::ostringstream m;
    m << "--p-min-kPa " << o.p_min_kPa << ": the derivatives are not finite at P = " << result.worst_pressure_pa / 1e3
      << " kPa, eps = " << result.worst_strain << " (the pressure is too close to 0); choose a larger --p-min-kPa";
    throw InputError(m.str());
  }

  inputs["pressure_min_Pa"] = grid.pressure_min_pa;
  inputs["pressure_max_Pa"] = grid.pressure_max_pa;
  inputs["pressure_points"] = grid.pressure_points;
  inputs["strain_points"] = grid.strain_points;

  std::ostringstream csv;
  csv << "psys_Pa,units,fd_relative_step,pressure_Pa,strain,force_N,kappa_F,kappa_eps";
  AppendEstimatesHeader(csv, "dF_dkappa_F_N");
  AppendEstimatesHeader(csv, "dF_dkappa_eps_N");
  AppendEstimatesHeader(csv, "dF_dF_fit_N_per_N");
  AppendEstimatesHeader(csv, "dF_deps_fit_N");
  AppendEstimatesHeader(csv, "dF_dP_N_per_Pa");
  AppendEstimatesHeader(csv, "batch_dF_dP_act_N_per_Pa");
  AppendEstimatesHeader(csv, "batch_dF_dP_sys_N_per_Pa");
  AppendEstimatesHeader(csv, "orderly_dF_dP_act_N_per_Pa");
  AppendEstimatesHeader(csv, "orderly_dF_dP_sys_N_per_Pa");
  csv << ",ratio_eps_to_F_10pct,max_relative_disagreement\n";
  nlohmann::json points = nlohmann::json::array();
  for (const SensitivitySummary& s : result.points) {
    csv << CsvNumber(p_sys) << "," << o.units << "," << CsvNumber(o.fd_step) << "," << CsvNumber(s.pressure_pa) << ","
        << CsvNumber(s.strain) << "," << CsvNumber(s.force_n) << "," << CsvNumber(s.kappa_F) << ","
        << CsvNumber(s.kappa_eps);
    for (const DerivativeEstimates* d :
         {&s.dF_dkappa_F, &s.dF_dkappa_eps, &s.dF_dF_fit, &s.dF_deps_fit, &s.dF_dP, &s.batch.dF_dP_act,
          &s.batch.dF_dP_sys, &s.orderly.dF_dP_act, &s.orderly.dF_dP_sys}) {
      AppendEstimates(csv, *d);
    }
    csv << "," << CsvNumber(s.ratio_eps_to_F_10pct) << "," << CsvNumber(s.max_relative_disagreement) << "\n";
    points.push_back(SummaryJson(s));
  }
  const nlohmann::json summary = {{"points", result.points.size()},
                                  {"skipped_buckled_points", result.skipped_buckled},
                                  {"max_relative_disagreement", result.max_relative_disagreement},
                                  {"worst_pressure_Pa", result.worst_pressure_pa},
                                  {"worst_strain", result.worst_strain}};
  const std::string csv_path = folder.Write("sensitivity_grid.csv", csv.str());
  const std::string json_path = folder.WriteJson(
      "sensitivity_grid.json",
      {{"inputs", inputs},
       {"provenance", Provenance(inputs, {{"--actuator", ProvenanceJsonFile(o.actuator_file, ActuatorToJson(data))}})},
       {"summary", summary},
       {"field_units", FieldUnits()},
       {"points", points}});
  nlohmann::json printed = summary;
  printed["csv"] = csv_path;
  printed["json"] = json_path;
  return printed;
}

const Command<SensitivityCliOptions>& SensitivityCommand() {
  using O = SensitivityCliOptions;
  const NumericRange positive{0.0, 1e300, true};
  static const Command<O> command{
      {.name = "sensitivity",
       .python = "sensitivity",
       .description =
           "Force sensitivities dF/dkappa_F, dF/dkappa_eps, dF/dF_fit, dF/deps_fit (docs/model.md E33-E38) and the\n"
           "bundle pressure sensitivities (E29-E32), each by closed form, automatic differentiation (ceres::Jet)\n"
           "and central finite differences. One point prints JSON; --grid --out DIR writes a (P, eps) grid."},
      {
          ActuatorRow(&O::actuator_file),
          {{.flag = "--pressure-kPa",
            .python = "pressure_kPa",
            .help = "pressure P, 0 < P <= P_sys",
            .unit = "kPa",
            .range = positive},
           &O::pressure_kPa},
          {{.flag = "--strain",
            .python = "strain",
            .help = "strain eps, 0 <= eps < eps_fit(P)",
            .unit = "-",
            .range = NumericRange{0.0, 1e300}},
           &O::strain},
          {{.flag = "--units",
            .python = "units",
            .help = "active MUs n of the bundle (E29-E32)",
            .range = NumericRange{1, kMaxUnitsPerBundle}},
           &O::units},
          SupplyPressureRow(&O::psys_kPa, positive),
          {{.flag = "--fd-step",
            .python = "fd_step",
            .help = "central-difference step, relative to the parameter",
            .unit = "-",
            .range = NumericRange{0.0, 0.01, true, true}},
           &O::fd_step},
          {{.flag = "--grid",
            .python = "grid",
            .help = "evaluate over a (pressure, strain) grid, unbuckled points only"},
           &O::grid},
          OutRow(&O::out_dir, "output folder for --grid (sensitivity_grid.csv, sensitivity_grid.json)", false),
          {{.flag = "--p-min-kPa",
            .python = "p_min_kPa",
            .help = "grid: lowest pressure",
            .unit = "kPa",
            .range = positive},
           &O::p_min_kPa},
          {{.flag = "--p-max-kPa",
            .python = "p_max_kPa",
            .help = "grid: highest pressure (default P_sys)",
            .unit = "kPa",
            .range = positive},
           &O::p_max_kPa},
          {{.flag = "--pressure-points",
            .python = "pressure_points",
            .help = "grid: pressures",
            .range = NumericRange{1, 10000}},
           &O::pressure_points},
          {{.flag = "--strain-points",
            .python = "strain_points",
            .help = "grid: strains from 0 to max eps_fit",
            .range = NumericRange{2, 10000}},
           &O::strain_points},
      }};
  return command;
}

CommandEntry SensitivityEntry() {
  return MakeEntry<SensitivityCliOptions>(
      SensitivityCommand(), [](const SensitivityCliOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunSensitivity(o, f); });
      });
}

}  // namespace famvr::commands
