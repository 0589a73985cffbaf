// famvr simulate: closed-loop simulations of a study file (docs/model.md sections
// 5-7, 10): one CSV time series per run and a summary.json.

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "core/simulator.h"
#include "core/static_hold.h"
#include "core/units.h"
#include "studies/cli/cli_common.h"
#include "studies/cli/command_runs.h"
#include "studies/cli/commands.h"
#include "studies/cli/switching_options.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr::cli {

namespace {

/// Every K-th sample as a CSV row (units in the column names) and, when `columns` is
/// given, the same values in memory (the Python module).
class CsvTrace : public TraceSink {
 public:
  /// `samples`: the run's sample count, to reserve the columns (no allocation while simulating).
  /// `actual`: valve models (X8-X10) add the MUs' actual pressures next to the commands.
  CsvTrace(int every, int units, size_t samples, bool text, SimulateTrace* columns, bool actual = false)
      : every_(every), text_on_(text), actual_(actual), columns_(columns) {
    std::vector<std::string> names = {"t_s", "theta_des_deg", "theta_deg", "F_tot_N", "n_plus", "n_minus"};
    for (int i = 1; i <= units; ++i) names.push_back("P_plus_" + std::to_string(i) + "_kPa");
    for (int i = 1; i <= units; ++i) names.push_back("P_minus_" + std::to_string(i) + "_kPa");
    if (actual_) {
      for (int i = 1; i <= units; ++i) names.push_back("P_plus_" + std::to_string(i) + "_actual_kPa");
      for (int i = 1; i <= units; ++i) names.push_back("P_minus_" + std::to_string(i) + "_actual_kPa");
    }
    if (text_on_) {
      for (size_t c = 0; c < names.size(); ++c) (text_ += c ? "," : "") += names[c];
      text_ += '\n';
    }
    if (columns_ != nullptr) {
      columns_->columns = names;
      columns_->values.assign(names.size(), {});
      for (std::vector<double>& v : columns_->values) v.reserve(samples / static_cast<size_t>(every) + 2);
    }
  }
  void Record(const TraceSample& s) override {
    if (s.k % every_ != 0) return;
    if (text_on_) {
      text_ += FormatNumber(s.t_s) + ',' + FormatNumber(s.theta_des_rad * kRadToDeg) + ',' +
               FormatNumber(s.theta_rad * kRadToDeg) + ',' + FormatNumber(s.F_tot_n) + ',' + std::to_string(s.n_plus) +
               ',' + std::to_string(s.n_minus);
      for (int i = 0; i < s.units; ++i) text_ += ',' + FormatNumber(s.P_plus_pa[i] / 1e3);
      for (int i = 0; i < s.units; ++i) text_ += ',' + FormatNumber(s.P_minus_pa[i] / 1e3);
      if (actual_) {
        for (int i = 0; i < s.units; ++i) text_ += ',' + FormatNumber(s.P_plus_actual_pa[i] / 1e3);
        for (int i = 0; i < s.units; ++i) text_ += ',' + FormatNumber(s.P_minus_actual_pa[i] / 1e3);
      }
      text_ += '\n';
    }
    if (columns_ != nullptr) {
      std::vector<std::vector<double>>& v = columns_->values;
      v[0].push_back(s.t_s);
      v[1].push_back(s.theta_des_rad * kRadToDeg);
      v[2].push_back(s.theta_rad * kRadToDeg);
      v[3].push_back(s.F_tot_n);
      v[4].push_back(s.n_plus);
      v[5].push_back(s.n_minus);
      for (int i = 0; i < s.units; ++i) v[6 + i].push_back(s.P_plus_pa[i] / 1e3);
      for (int i = 0; i < s.units; ++i) v[6 + s.units + i].push_back(s.P_minus_pa[i] / 1e3);
      if (actual_) {
        for (int i = 0; i < s.units; ++i) v[6 + 2 * s.units + i].push_back(s.P_plus_actual_pa[i] / 1e3);
        for (int i = 0; i < s.units; ++i) v[6 + 3 * s.units + i].push_back(s.P_minus_actual_pa[i] / 1e3);
      }
    }
  }
  const std::string& text() const { return text_; }

 private:
  int every_;
  bool text_on_;
  bool actual_;
  SimulateTrace* columns_;
  std::string text_;
};

/// The CSV of a run is built in memory: refuse one above kMaxCsvBytes, with the estimate.
constexpr double kMaxCsvBytes = 4e9;

void RequireModestCsv(const SimulationConfig& config, int every, const std::string& where) {
  const double samples = std::ceil(config.trajectory.total_time_s() / config.Ts_s);
  const double bytes = std::ceil(samples / every) * (6 + 2 * config.arm.units_per_bundle) * 12.0;  // ~12 per cell
  if (bytes > kMaxCsvBytes) {
    std::ostringstream m;
    m << where << ": " << samples << " samples with --every " << every << " would make a CSV of about " << bytes / 1e9
      << " GB (at most " << kMaxCsvBytes / 1e9 << " GB); write every K-th sample with a larger --every";
    throw InputError(m.str());
  }
}

void ApplyOverrides(const SimulateOptions& o, nlohmann::json& spec) {
  // SetStudyField keeps the two trajectory forms exclusive: explicit ends
  // replace a range given by the study and vice versa (a range flag wins over
  // end flags, being applied last).
  if ((o.theta_start_deg || o.theta_end_deg) && (o.range_deg || o.center_deg)) {
    throw InputError(std::string(o.theta_start_deg ? "--theta-start-deg" : "--theta-end-deg") + " and " +
                     (o.range_deg ? "--range-deg" : "--center-deg") +
                     " conflict: give the lift's ends or its range (and center), not both");
  }
  const auto set = [&spec](const char* path, const auto& value) {
    if (value) SetStudyField(spec, path, *value);
  };
  set("scheme", o.scheme);
  set("controller.scenario", o.scenario);
  set("controller.c_SF", o.c_SF);
  set("controller.s_F", o.s_F);
  set("controller.s_eps", o.s_eps);
  set("controller.KP", o.KP);
  set("controller.KI", o.KI);
  set("controller.KD", o.KD);
  set("controller.Ts_s", o.Ts_s);
  set("controller.substeps", o.substeps);
  set("controller.hysteresis", o.hysteresis);
  set("controller.min_dwell_s", o.min_dwell_s);
  set("arm.units_per_bundle", o.units);
  set("arm.M_ext_kg", o.M_ext_kg);
  if (o.psys_kPa) SetStudyField(spec, "arm.P_sys_Pa", *o.psys_kPa * 1e3);
  set("trajectory.duration_s", o.duration_s);
  set("trajectory.hold_before_s", o.hold_before_s);
  set("trajectory.hold_after_s", o.hold_after_s);
  set("trajectory.theta_start_deg", o.theta_start_deg);
  set("trajectory.theta_end_deg", o.theta_end_deg);
  set("trajectory.range_deg", o.range_deg);
  set("trajectory.center_deg", o.center_deg);
  set("fluid", o.fluid);
  set("valve.model", o.valve);
  set("valve.tau_s", o.valve_tau_s);
  set("valve.C_m3_per_s_Pa", o.valve_C);
  set("valve.b_c", o.valve_b_c);
  set("valve.dP_band_Pa", o.valve_dP_band_Pa);
}

nlohmann::ordered_json RunSummary(const std::string& name, const SimulationConfig& config, const SimulationResult& r,
                                  double wall_s, const std::string& csv_file) {
  nlohmann::ordered_json transitions = nlohmann::ordered_json::array();
  for (const Transition& t : r.transitions) {
    transitions.push_back(
        {{"bundle", std::string(BundleSideName(t.bundle))}, {"t_s", t.t_s}, {"from", t.from}, {"to", t.to}});
  }
  const ControllerModelSpec& m = config.controller_model;
  nlohmann::ordered_json summary = {{"name", name},
                                    {"scheme", std::string(SchemeName(config.scheme))},
                                    {"controller",
                                     {{"uncorrected", m.uncorrected},
                                      {"s_F", m.s_F},
                                      {"s_eps", m.s_eps},
                                      {"c_SF", m.c_SF},
                                      {"hysteresis", config.switching.hysteresis},
                                      {"min_dwell_s", config.switching.min_dwell_s}}},
                                    {"efficiency", NumberOrNull(r.efficiency)},
                                    {"W_out_J", r.W_out_J},
                                    {"E_in_J", r.E_in_J},
                                    {"mechanical_energy_change_J", r.mechanical_energy_change_J},
                                    {"IAE_rad_s", r.IAE_rad_s},
                                    {"max_abs_error_deg", r.max_abs_error_deg},
                                    {"final_theta_deg", r.final_state.theta_rad * kRadToDeg},
                                    {"switches", {{"plus", r.switches_plus}, {"minus", r.switches_minus}}},
                                    {"reversals", {{"plus", r.reversals_plus}, {"minus", r.reversals_minus}}},
                                    {"max_units_plus", r.max_units_plus},
                                    {"chatter", r.chatter},
                                    {"transitions", transitions},
                                    {"unreachable_samples", r.unreachable_samples},
                                    {"steps", r.steps},
                                    {"Ts_s", config.Ts_s},
                                    {"substeps", config.substeps},
                                    {"wall_s", wall_s},
                                    {"csv", csv_file}};
  const FluidValveParameters& fv = config.fluid_valve;
  if (!fv.StudyModel()) {  // docs/model.md section 13; the study's model keeps its summary as it was
    nlohmann::ordered_json fluid = {{"fluid", std::string(FluidName(fv.fluid))},
                                    {"valve", std::string(ValveName(fv.valve))},
                                    {"pressure_error_rms_kPa", r.pressure_error_rms_Pa / 1e3},
                                    {"pressure_error_max_kPa", r.pressure_error_max_Pa / 1e3},
                                    {"max_substeps_per_sample", r.max_substeps_per_sample}};
    if (fv.valve == ValveModel::kFirstOrder) fluid["tau_s"] = fv.tau_s;
    if (fv.valve == ValveModel::kIso6358) {
      fluid["C_m3_per_s_Pa"] = fv.C_m3_per_s_Pa;
      fluid["b_c"] = fv.b_c;
      fluid["dP_band_Pa"] = fv.dP_band_Pa;
    }
    if (fv.fluid == FluidModel::kAir) {
      fluid["air_mass_drawn_kg"] = r.air_mass_drawn_kg;
      fluid["air_mass_vented_kg"] = r.air_mass_vented_kg;
      fluid["air_mass_change_kg"] = r.air_mass_change_kg;
      fluid["peak_valve_flow_kg_per_s"] = r.peak_valve_flow_kg_per_s;
      fluid["supply_exergy_J_per_kg"] = SupplyAirExergyJ_per_kg(config.arm.P_sys_Pa);
    }
    summary["fluid_valve"] = fluid;
  }
  return summary;
}

}  // namespace

nlohmann::json RunSimulate(const SimulateOptions& o, SimulateRecord* record) {
  if (o.out_dir.empty() && record == nullptr) throw InputError("simulate: an output folder is required (--out DIR)");
  if (o.every < 1) throw InputError("simulate: every must be >= 1, got " + std::to_string(o.every));
  const nlohmann::json study = ResolveStudyReferences(o.study ? *o.study : ReadJsonFile(o.study_file), o.study_file);
  std::vector<StudyRun> runs = ExpandRuns(study, o.study_file);
  if (!o.run.empty()) {
    std::string names;
    for (const StudyRun& run : runs) names += (names.empty() ? "" : ", ") + run.name;
    std::erase_if(runs, [&](const StudyRun& run) { return run.name != o.run; });
    if (runs.empty())
      throw InputError("--run: no run named \"" + o.run + "\" in " + o.study_file + " (runs: " + names + ")");
  }
  // Validate every run before simulating any, so a bad run fails fast.
  std::vector<SimulationConfig> configs;
  nlohmann::json resolved_runs = nlohmann::json::array();  // the runs after overrides, for the provenance
  for (StudyRun& run : runs) {
    ApplyOverrides(o, run.spec);
    resolved_runs.push_back(run.spec);
    configs.push_back(ParseSimulationConfig(run.spec, o.study_file + " run " + run.name));
  }
  for (size_t i = 0; i < runs.size(); ++i) RequireModestCsv(configs[i], o.every, o.study_file + " run " + runs[i].name);
  const bool files = !o.out_dir.empty();
  if (files) EnsureDirectory(o.out_dir);
  if (record != nullptr) record->traces.assign(runs.size(), {});

  nlohmann::ordered_json summary = {
      {"study", o.study_file},
      {"every", o.every},
      {"provenance", Provenance({{"runs", resolved_runs}}, {{"--study", ProvenanceJsonFile(o.study_file, study)}})},
      {"runs", nlohmann::ordered_json::array()}};
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string& name = runs[i].name;
    const SimulationConfig& config = configs[i];
    if (const auto shortfall = FindStaticHoldShortfall(config)) {
      std::cerr << "famvr: warning: run " << name << ": the " << BundleSideName(shortfall->bundle)
                << " bundle cannot hold the arm statically at theta = " << shortfall->theta_rad * kRadToDeg
                << " deg: it needs " << shortfall->required_force_n << " N, " << config.arm.units_per_bundle
                << " units at P_sys = " << config.arm.P_sys_Pa / 1e3 << " kPa give " << shortfall->available_force_n
                << " N\n";
    }
    std::cerr << "famvr: simulate: run " << (i + 1) << "/" << runs.size() << " " << name << " ("
              << SchemeName(config.scheme) << ", " << config.trajectory.total_time_s() << " s)...\n";
    const auto samples = static_cast<size_t>(config.trajectory.total_time_s() / config.Ts_s) + 1;
    CsvTrace trace(o.every, config.arm.units_per_bundle, samples, files,
                   record != nullptr ? &record->traces[i] : nullptr, config.fluid_valve.PressureStates());
    const auto start = std::chrono::steady_clock::now();
    SimulationResult result;
    try {
      result = Simulate(config, &trace);
    } catch (const SimulationDomainError& e) {  // nothing of the run is written
      throw InputError(o.study_file + " run " + name + ": " + e.what());
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string csv_file = name + ".csv";
    summary["runs"].push_back(RunSummary(name, config, result, wall_s, files ? csv_file : ""));
    if (files) {
      WriteFileAtomically(o.out_dir + "/" + csv_file, trace.text());
      WriteFileAtomically(o.out_dir + "/summary.json", summary.dump(2) + "\n");  // after every run
    }
    std::ostringstream line;
    line << "famvr: simulate: " << name << ": " << SchemeName(config.scheme) << ", efficiency " << result.efficiency
         << ", IAE " << result.IAE_rad_s << " rad s, max error " << result.max_abs_error_deg << " deg, switches +"
         << result.switches_plus << "/-" << result.switches_minus << ", reversals +" << result.reversals_plus << "/-"
         << result.reversals_minus << ", chatter " << (result.chatter ? "yes" : "no") << ", " << result.steps
         << " steps in " << wall_s << " s\n";
    std::cerr << line.str();
  }
  if (record != nullptr) record->summary = summary;
  nlohmann::json printed = {{"summary", files ? o.out_dir + "/summary.json" : ""}, {"runs", nlohmann::json::array()}};
  for (const auto& run : summary["runs"]) {
    printed["runs"].push_back({{"name", run["name"]},
                               {"csv", files ? o.out_dir + "/" + run["csv"].get<std::string>() : ""},
                               {"scheme", run["scheme"]},
                               {"efficiency", run["efficiency"]},
                               {"IAE_rad_s", run["IAE_rad_s"]},
                               {"chatter", run["chatter"]}});
  }
  return printed;
}

void RegisterSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Closed-loop simulation of the arm (docs/model.md sections 5-7, 10) for every run of a study file:\n"
      "writes DIR/NAME.csv (every K-th sample) and DIR/summary.json; field flags override every run.");
  cmd->add_option("--study", o->study_file, "study file (JSON)")->required();
  cmd->add_option("--out", o->out_dir, "output folder (created)")->required();
  cmd->add_option("--every", o->every, "write every K-th sample to the CSV")
      ->check(CLI::Range(1, 1000000000))
      ->capture_default_str();
  cmd->add_option("--run", o->run, "simulate only the run with this name");
  cmd->add_option("--scheme", o->scheme, "recruitment scheme: batch, orderly or semu");
  cmd->add_option("--scenario", o->scenario,
                  "controller model scenario (docs/model.md section 7), e.g. corrected, under_eps");
  cmd->add_option("--c-sf", o->c_SF, "chatter safety factor c_SF")->check(InRange(ranges::kModelScale));
  cmd->add_option("--s-f", o->s_F, "controller scale s_F of F_fit")->check(InRange(ranges::kModelScale));
  cmd->add_option("--s-eps", o->s_eps, "controller scale s_eps of eps_fit")->check(InRange(ranges::kModelScale));
  cmd->add_option("--kp", o->KP, "K_P [N/rad]")->check(InRange(ranges::kGain));
  cmd->add_option("--ki", o->KI, "K_I [N/(rad s)]")->check(InRange(ranges::kGain));
  cmd->add_option("--kd", o->KD, "K_D [N s/rad]")->check(InRange(ranges::kGain));
  cmd->add_option("--ts-s", o->Ts_s, "controller sample time Ts [s]")->check(InRange(ranges::kSampleTimeS));
  cmd->add_option("--substeps", o->substeps, "RK4 steps per sample")->check(CLI::Range(1, 1000));
  cmd->add_option("--hysteresis", o->hysteresis,
                  "hysteresis band h on de-recruitment, a fraction of F_max, 0 <= h < 1 (docs/model.md, X1-X3)")
      ->check(HysteresisRange());
  cmd->add_option("--min-dwell-s", o->min_dwell_s,
                  "minimum dwell t_d [s] before a down-switch (docs/model.md, X4); up-switches never wait")
      ->check(AtLeast(0.0));
  cmd->add_option("--units", o->units, "MUs per bundle N")->check(CLI::Range(1, kMaxUnitsPerBundle));
  cmd->add_option("--m-ext-kg", o->M_ext_kg, "tip mass M_ext [kg]")->check(InRange(ranges::kMassKg));
  cmd->add_option("--psys-kPa", o->psys_kPa, "supply pressure P_sys [kPa]")->check(InRange(kPressureKPa));
  cmd->add_option("--duration-s", o->duration_s, "lift duration [s]")->check(InRange(ranges::kDurationS));
  cmd->add_option("--theta-start-deg", o->theta_start_deg, "start angle [deg]")->check(InRange(ranges::kAngleDeg));
  cmd->add_option("--theta-end-deg", o->theta_end_deg, "end angle [deg]")->check(InRange(ranges::kAngleDeg));
  cmd->add_option("--range-deg", o->range_deg, "lift range [deg] (start = center - range/2)")
      ->check(InRange(ranges::kRangeDeg));
  cmd->add_option("--center-deg", o->center_deg, "lift center [deg]")->check(InRange(ranges::kAngleDeg));
  cmd->add_option("--hold-before-s", o->hold_before_s, "hold before the lift [s]")->check(InRange(ranges::kHoldS));
  cmd->add_option("--hold-after-s", o->hold_after_s, "hold after the lift [s]")->check(InRange(ranges::kHoldS));
  cmd->add_option("--fluid", o->fluid, "working fluid: incompressible (the study's) or air (X5-X7)");
  cmd->add_option("--valve", o->valve, "valve model: ideal, first_order (X8) or iso6358 (X9, X10; air)");
  cmd->add_option("--valve-tau-s", o->valve_tau_s, "first-order valve time constant tau_v [s]");
  cmd->add_option("--valve-c", o->valve_C, "ISO 6358 sonic conductance C [m^3/(s Pa)]");
  cmd->add_option("--valve-b-c", o->valve_b_c, "ISO 6358 critical pressure ratio b_c, in (0, 1)");
  cmd->add_option("--valve-dp-band-pa", o->valve_dP_band_Pa, "ISO 6358 closing band dP_band [Pa]");
  cmd->callback([o] { RunSimulate(*o); });
}

}  // namespace famvr::cli
