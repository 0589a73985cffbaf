// famvr simulate: closed-loop simulations of a study file (docs/model.md sections
// 5-7, 10): one CSV time series per run and a summary.json.

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include "core/simulator.h"
#include "core/static_hold.h"
#include "core/units.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/switching_options.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr::commands {

namespace {

/// Every K-th sample as a CSV row (units in the column names) and, when `columns` is
/// given, the same values in memory (the Python module).
class CsvTrace : public TraceSink {
 public:
  /// `samples`: the run's sample count, to reserve the columns (no allocation while simulating).
  /// `actual`: valve models (X8-X10) add the MUs' actual pressures next to the commands.
  /// `adaptive`: the adaptive law's estimates s_F_hat, s_eps_hat (docs/model.md section 19) at the end.
  CsvTrace(int every, int units, size_t samples, bool text, SimulateTrace* columns, bool actual = false,
           bool adaptive = false)
      : every_(every), text_on_(text), actual_(actual), adaptive_(adaptive), columns_(columns) {
    std::vector<std::string> names = {"t_s", "theta_des_deg", "theta_deg", "F_tot_N", "n_plus", "n_minus"};
    for (int i = 1; i <= units; ++i) names.push_back("P_plus_" + std::to_string(i) + "_kPa");
    for (int i = 1; i <= units; ++i) names.push_back("P_minus_" + std::to_string(i) + "_kPa");
    if (actual_) {
      for (int i = 1; i <= units; ++i) names.push_back("P_plus_" + std::to_string(i) + "_actual_kPa");
      for (int i = 1; i <= units; ++i) names.push_back("P_minus_" + std::to_string(i) + "_actual_kPa");
    }
    if (adaptive_) {
      names.push_back("s_F_hat");
      names.push_back("s_eps_hat");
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
      if (adaptive_) text_ += ',' + FormatNumber(s.s_F_hat) + ',' + FormatNumber(s.s_eps_hat);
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
      if (adaptive_) {
        v[v.size() - 2].push_back(s.s_F_hat);
        v[v.size() - 1].push_back(s.s_eps_hat);
      }
    }
  }
  const std::string& text() const { return text_; }

 private:
  int every_;
  bool text_on_;
  bool actual_;
  bool adaptive_;
  SimulateTrace* columns_;
  std::string text_;
};

/// Every sample of a run for a synthetic recording (docs/model.md section 18): t, theta, theta_des
/// and the MU pressures the plant sees (the actual ones with valve models, else the held commands).
class RecordingTrace : public TraceSink {
 public:
  RecordingTrace(int units, size_t samples) : units_(units) {
    t_.reserve(samples);
    theta_.reserve(samples);
    theta_des_.reserve(samples);
    pressure_.reserve(samples * 2 * static_cast<size_t>(units));
  }
  void Record(const TraceSample& s) override {
    t_.push_back(s.t_s);
    theta_.push_back(s.theta_rad);
    theta_des_.push_back(s.theta_des_rad);
    for (int i = 0; i < units_; ++i) pressure_.push_back(s.P_plus_actual_pa[i]);
    for (int i = 0; i < units_; ++i) pressure_.push_back(s.P_minus_actual_pa[i]);
  }
  /// The recording's CSV: every `every`-th sample with Gaussian noise. Held pressures (ideal valves)
  /// are recorded as their mean over the recording period centred on the sample (a sensor
  /// averaging over its period; an instantaneous sample of a step would lag the replay's linear
  /// interpolation by half a period); continuous pressures (valve models) as they are.
  std::string Csv(int every, bool held, double sigma_theta_deg, double sigma_p_pa, std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::string out = "t_s,theta_deg";
    for (const char* side : {"plus", "minus"}) {
      for (int i = 1; i <= units_; ++i) out += std::string(",P_") + side + "_" + std::to_string(i) + "_Pa";
    }
    out += ",theta_des_deg\n";
    const long n = static_cast<long>(t_.size());
    const int per = 2 * units_;
    for (long k = 0; k < n; k += every) {
      out += FormatNumber(t_[k]) + "," + FormatNumber(theta_[k] * kRadToDeg + sigma_theta_deg * normal(rng));
      for (int j = 0; j < per; ++j) {
        double p = pressure_[k * per + j];
        if (held) {
          // Mean of the held steps over [t_k - every/2, t_k + every/2] (in samples): sample i holds
          // over [i, i + 1); clipped at the run's ends.
          double sum = 0.0, weight = 0.0;
          const double lo = static_cast<double>(k) - 0.5 * every, hi = static_cast<double>(k) + 0.5 * every;
          for (long i = static_cast<long>(std::floor(lo)); i < static_cast<long>(std::ceil(hi)); ++i) {
            if (i < 0 || i >= n) continue;
            const double w = std::min(hi, i + 1.0) - std::max(lo, static_cast<double>(i));
            if (w <= 0.0) continue;
            sum += w * pressure_[i * per + j];
            weight += w;
          }
          p = sum / weight;
        }
        out += "," + FormatNumber(p + sigma_p_pa * normal(rng));
      }
      out += "," + FormatNumber(theta_des_[k] * kRadToDeg) + "\n";
    }
    return out;
  }

 private:
  int units_;
  std::vector<double> t_, theta_, theta_des_, pressure_;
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
  set("controller.resistance", o.resistance);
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
  if (o.units) {  // a listed bundle gives N (docs/model.md section 16): --units would be ignored or contradict it
    for (const char* key : {"bundle", "bundle_plus", "bundle_minus"}) {
      if (spec.contains(key) && spec[key].is_object() && spec[key].contains("units")) {
        throw InputError("--units " + std::to_string(*o.units) + ": the study " +
                         (o.study_file.empty() ? std::string("object") : o.study_file) + " lists the MUs of its \"" +
                         key + "\", which give N; remove --units or the listed bundle");
      }
    }
  }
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
  if (SimulationHasResistance(config)) {  // docs/model.md section 17; without it the summary is as it was
    summary["resistive"] = {{"resistance", m.model_resistance ? "modelled" : "ignored"},
                            {"max_bulge_mm", r.max_bulge_mm}};
  }
  if (config.adaptation.enabled) {  // docs/model.md section 19; off, the summary is as it was
    const AdaptationParameters& a = config.adaptation.parameters;
    summary["adaptive"] = {{"s_F_hat_final", r.s_F_hat_final},
                           {"s_eps_hat_final", r.s_eps_hat_final},
                           {"convergence_time_s", r.estimate_convergence_time_s},
                           {"convergence_tolerance", a.convergence_tolerance},
                           {"estimator_updates", r.estimator_updates},
                           {"forgetting", a.forgetting},
                           {"filter_bandwidth_Hz", a.filter_bandwidth_hz},
                           {"dead_zone_N_m", a.dead_zone_N_m},
                           {"pressures", std::string(AdaptationPressuresName(a.pressures))}};
  }
  if (config.sensor.active() || config.sensor.derivative_filter_hz > 0.0) {
    summary["sensor"] = {{"sigma_theta_deg", config.sensor.sigma_theta_rad * kRadToDeg},
                         {"resolution_deg", config.sensor.resolution_rad * kRadToDeg},
                         {"seed", config.sensor.seed},
                         {"derivative_filter_Hz", config.sensor.derivative_filter_hz}};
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
  int record_every = 1;
  if (!o.record_file.empty()) {
    if (runs.size() != 1) {
      throw InputError("--record: the study has " + std::to_string(runs.size()) +
                       " runs; record one of them (--run NAME)");
    }
    const double Ts = configs[0].Ts_s;
    if (o.sample_rate_hz) {
      const double ratio = 1.0 / (*o.sample_rate_hz * Ts);
      record_every = static_cast<int>(std::lround(ratio));
      if (record_every < 1 || std::abs(ratio - record_every) > 1e-9 * ratio) {
        throw InputError("--sample-rate-hz " + FormatNumber(*o.sample_rate_hz) + ": the recording samples every K-th " +
                         "control sample, so 1 / (rate Ts) must be a whole number (Ts = " + FormatNumber(Ts) + " s)");
      }
    }
  }
  const bool files = !o.out_dir.empty();
  if (files) EnsureDirectory(o.out_dir);
  if (record != nullptr) record->traces.assign(runs.size(), {});

  nlohmann::ordered_json summary = {
      {"study", o.study_file},
      {"every", o.every},
      {"provenance",
       Provenance(o.record_file.empty()
                      ? nlohmann::json{{"runs", resolved_runs}}
                      : nlohmann::json{{"runs", resolved_runs},
                                       {"record",
                                        {{"file", o.record_file},
                                         {"sample_rate_hz",
                                          o.sample_rate_hz ? nlohmann::json(*o.sample_rate_hz) : nlohmann::json()},
                                         {"sigma_theta_deg", o.sigma_theta_deg},
                                         {"sigma_p_pa", o.sigma_p_pa},
                                         {"seed", o.seed}}}},
                  {{"--study", ProvenanceJsonFile(o.study_file, study)}})},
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
    if (o.progress)
      std::cerr << "famvr: simulate: run " << (i + 1) << "/" << runs.size() << " " << name << " ("
                << SchemeName(config.scheme) << ", " << config.trajectory.total_time_s() << " s)...\n";
    const auto samples = static_cast<size_t>(config.trajectory.total_time_s() / config.Ts_s) + 1;
    CsvTrace trace(o.every, config.arm.units_per_bundle, samples, files,
                   record != nullptr ? &record->traces[i] : nullptr, config.fluid_valve.PressureStates(),
                   config.adaptation.enabled);
    const auto start = std::chrono::steady_clock::now();
    SimulationResult result;
    std::optional<RecordingTrace> recording;
    // Both sinks from one run: the CSV trace and the recording's samples.
    struct Both : TraceSink {
      TraceSink* a;
      TraceSink* b;
      void Record(const TraceSample& s) override {
        a->Record(s);
        if (b != nullptr) b->Record(s);
      }
    } both;
    both.a = &trace;
    both.b = nullptr;
    if (!o.record_file.empty()) {
      recording.emplace(config.arm.units_per_bundle, samples);
      both.b = &*recording;
    }
    try {
      result = Simulate(config, &both);
    } catch (const SimulationDomainError& e) {  // nothing of the run is written
      throw InputError(o.study_file + " run " + name + ": " + e.what());
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (recording) {
      WriteFileAtomically(o.record_file, recording->Csv(record_every, !config.fluid_valve.PressureStates(),
                                                        o.sigma_theta_deg, o.sigma_p_pa, o.seed));
      if (o.progress) std::cerr << "famvr: simulate: wrote the recording " << o.record_file << "\n";
    }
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
    if (o.progress) std::cerr << line.str();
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

const Command<SimulateOptions>& SimulateCommand() {
  using O = SimulateOptions;
  const auto scale = [](const char* flag, const char* python, std::optional<double> O::*member, const char* help) {
    return Option<O>{{.flag = flag, .python = python, .help = help, .unit = "-", .range = ranges::kModelScale}, member};
  };
  const auto quantity = [](const char* flag, const char* python, std::optional<double> O::*member, const char* help,
                           const char* unit, NumericRange range) {
    return Option<O>{{.flag = flag, .python = python, .help = help, .unit = unit, .range = range}, member};
  };
  static const Command<O> command{
      {.name = "simulate",
       .python = "simulate",
       .description =
           "Closed-loop simulation of the arm (docs/model.md sections 5-7, 10) for every run of a study file:\n"
           "writes DIR/NAME.csv (every K-th sample) and DIR/summary.json; field flags override every run."},
      {
          StudyRow(&O::study_file, &O::study, false, "study file (JSON)"),
          OutRow(&O::out_dir, "output folder (created)"),
          {{.flag = "--every",
            .python = "every",
            .help = "write every K-th sample to the CSV",
            .range = NumericRange{1, 1000000000}},
           &O::every},
          {{.flag = "--run", .python = "run", .help = "simulate only the run with this name"}, &O::run},
          {{.flag = "--scheme", .python = "scheme", .help = "recruitment scheme: batch, orderly or semu"}, &O::scheme},
          {{.flag = "--scenario",
            .python = "scenario",
            .help = "controller model scenario (docs/model.md section 7), e.g. corrected, under_eps"},
           &O::scenario},
          scale("--c-sf", "c_SF", &O::c_SF, "chatter safety factor c_SF"),
          ResistanceRow<O>(&O::resistance),
          scale("--s-f", "s_F", &O::s_F, "controller scale s_F of F_fit"),
          scale("--s-eps", "s_eps", &O::s_eps, "controller scale s_eps of eps_fit"),
          quantity("--kp", "KP", &O::KP, "K_P", "N/rad", ranges::kGain),
          quantity("--ki", "KI", &O::KI, "K_I", "N/(rad s)", ranges::kGain),
          quantity("--kd", "KD", &O::KD, "K_D", "N s/rad", ranges::kGain),
          quantity("--ts-s", "Ts_s", &O::Ts_s, "controller sample time Ts", "s", ranges::kSampleTimeS),
          {{.flag = "--substeps", .python = "substeps", .help = "RK4 steps per sample", .range = NumericRange{1, 1000}},
           &O::substeps},
          quantity("--hysteresis", "hysteresis", &O::hysteresis,
                   "hysteresis band h on de-recruitment, a fraction of F_max, 0 <= h < 1 (docs/model.md, X1-X3)", "-",
                   kHysteresisRange),
          quantity("--min-dwell-s", "min_dwell_s", &O::min_dwell_s,
                   "minimum dwell t_d before a down-switch (docs/model.md, X4); up-switches never wait", "s",
                   NumericRange{0.0, 1e300}),
          {{.flag = "--units",
            .python = "units",
            .help = "MUs per bundle N",
            .range = NumericRange{1, kMaxUnitsPerBundle}},
           &O::units},
          quantity("--m-ext-kg", "M_ext_kg", &O::M_ext_kg, "tip mass M_ext", "kg", ranges::kMassKg),
          quantity("--psys-kPa", "psys_kPa", &O::psys_kPa, "supply pressure P_sys", "kPa", kPressureKPa),
          quantity("--duration-s", "duration_s", &O::duration_s, "lift duration", "s", ranges::kDurationS),
          quantity("--theta-start-deg", "theta_start_deg", &O::theta_start_deg, "start angle", "deg",
                   ranges::kAngleDeg),
          quantity("--theta-end-deg", "theta_end_deg", &O::theta_end_deg, "end angle", "deg", ranges::kAngleDeg),
          quantity("--range-deg", "range_deg", &O::range_deg, "lift range (start = center - range/2)", "deg",
                   ranges::kRangeDeg),
          quantity("--center-deg", "center_deg", &O::center_deg, "lift center", "deg", ranges::kAngleDeg),
          quantity("--hold-before-s", "hold_before_s", &O::hold_before_s, "hold before the lift", "s", ranges::kHoldS),
          quantity("--hold-after-s", "hold_after_s", &O::hold_after_s, "hold after the lift", "s", ranges::kHoldS),
          {{.flag = "--fluid", .python = "fluid", .help = "working fluid: incompressible (the study's) or air (X5-X7)"},
           &O::fluid},
          {{.flag = "--valve",
            .python = "valve",
            .help = "valve model: ideal, first_order (X8) or iso6358 (X9, X10; air)"},
           &O::valve},
          {{.flag = "--valve-tau-s",
            .python = "valve_tau_s",
            .help = "first-order valve time constant tau_v",
            .unit = "s"},
           &O::valve_tau_s},
          {{.flag = "--valve-c", .python = "valve_C", .help = "ISO 6358 sonic conductance C", .unit = "m^3/(s Pa)"},
           &O::valve_C},
          {{.flag = "--valve-b-c",
            .python = "valve_b_c",
            .help = "ISO 6358 critical pressure ratio b_c, in (0, 1)",
            .unit = "-"},
           &O::valve_b_c},
          {{.flag = "--valve-dp-band-pa",
            .python = "valve_dP_band_Pa",
            .help = "ISO 6358 closing band dP_band",
            .unit = "Pa"},
           &O::valve_dP_band_Pa},
          {{.flag = "--record",
            .python = "record",
            .help = "also write a synthetic recording of the (one) run for famvr identify (docs/model.md section 18): "
                    "t_s, theta_deg, P_plus_i_Pa, P_minus_i_Pa, theta_des_deg, with noise",
            .path = true},
           &O::record_file},
          quantity("--sample-rate-hz", "sample_rate_hz", &O::sample_rate_hz,
                   "sample rate of the recording (default 1 / Ts; 1 / (rate Ts) a whole number)", "Hz",
                   NumericRange{0.0, 1e9, true}),
          {{.flag = "--sigma-theta-deg",
            .python = "sigma_theta_deg",
            .help = "Gaussian noise on the recorded angle",
            .unit = "deg",
            .range = NumericRange{0.0, 90.0}},
           &O::sigma_theta_deg},
          {{.flag = "--sigma-p-pa",
            .python = "sigma_p_pa",
            .help = "Gaussian noise on the recorded pressures",
            .unit = "Pa",
            .range = NumericRange{0.0, 1e8}},
           &O::sigma_p_pa},
          {{.flag = "--seed", .python = "seed", .help = "seed of the recording's noise (std::mt19937_64)"}, &O::seed},
      }};
  return command;
}

CommandEntry SimulateEntry() {
  return MakeEntry<SimulateOptions>(SimulateCommand(), [](SimulateOptions& o, const RunContext& context) {
    o.progress = context.progress;
    if (!context.in_memory) return CommandRun{.summary = RunSimulate(o), .print = false};
    SimulateRecord record;
    RunSimulate(o, &record);
    // In memory the runs' summaries only: summary.json's provenance (the resolved study) is in the
    // file when `out` is given, and converting it to Python was a third of a short lift's call.
    CommandRun run{.summary = {{"runs", nlohmann::json(record.summary["runs"])}}, .print = false};
    const nlohmann::json& runs = record.summary["runs"];
    for (size_t r = 0; r < record.traces.size(); ++r) {
      SimulateTrace& trace = record.traces[r];
      Table table{.name = r < runs.size() ? runs[r].value("name", std::string()) : std::string()};
      for (size_t c = 0; c < trace.columns.size(); ++c) {
        table.columns.push_back({.name = trace.columns[c], .numbers = std::move(trace.values[c])});
      }
      run.tables.push_back(std::move(table));
    }
    return run;
  });
}

}  // namespace famvr::commands
