// famvr identify: the plant from recorded lifts (docs/model.md section 18, X30, X31): the
// multiple-shooting estimate of the unknowns listed, their covariance, the residuals and, on a
// held-out recording, the single-shooting prediction (RMSE, NRMSE fit %).

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "core/simulator.h"
#include "core/units.h"
#include "fitting/plant_identification.h"
#include "fitting/recording_csv.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/io/input_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"

namespace famvr::commands {

namespace {

struct IdentifyOptions {
  std::string study_file;
  std::optional<nlohmann::json> study;
  std::string recording_file;
  std::string estimate;
  std::string out_dir;
  std::string validate_file;
  double segment_s = 0.5;
  std::optional<double> sigma_theta_deg;
  std::optional<double> pressure_floor_Pa;
  int pressure_noise_draws = 100;
};

std::vector<Unknown> ParseEstimateList(const std::string& list) {
  std::vector<Unknown> unknowns;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto first = name.find_first_not_of(' '), last = name.find_last_not_of(' ');
    if (first == std::string::npos) continue;
    unknowns.push_back(ParseUnknown(name.substr(first, last - first + 1)));
  }
  if (unknowns.empty()) throw InputError("--estimate: list at least one parameter (comma-separated)");
  return unknowns;
}

ReplayPlant PlantFromStudy(const nlohmann::json& study, const std::string& where) {
  const std::vector<StudyRun> runs = ExpandRuns(study, where);
  if (runs.size() != 1) {
    throw InputError(where + ": identify needs a study with one run (the nominal plant), found " +
                     std::to_string(runs.size()));
  }
  const SimulationConfig config = ParseSimulationConfig(runs[0].spec, where);
  ReplayPlant plant;
  plant.arm = config.arm;
  plant.plus = SimulationBundle(config, BundleSide::kPlus).truth;
  plant.minus = SimulationBundle(config, BundleSide::kMinus).truth;
  plant.fam_rest_length_m = config.truth.geometry().l0_m;
  plant.fixed_end = {config.bundle_plus.mounting == BundleMounting::kFixedEnd,
                     config.bundle_minus.mounting == BundleMounting::kFixedEnd};
  return plant;
}

Recording LoadRecording(const std::string& path, const std::string& flag, const std::optional<double>& floor) {
  RequireRegularFile(path, flag);
  Recording r = ReadRecordingCsv(path);
  if (floor) r.pressure_floor_pa = *floor;
  return r;
}

}  // namespace

CommandRun RunIdentify(const IdentifyOptions& o, OutputFolder& folder, bool in_memory) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Unknown> unknowns = ParseEstimateList(o.estimate);
  const nlohmann::json study = ResolveStudyReferences(o.study ? *o.study : ReadJsonFile(o.study_file), o.study_file);
  const ReplayPlant plant = PlantFromStudy(study, o.study_file);
  const Recording recording = LoadRecording(o.recording_file, "--recording", o.pressure_floor_Pa);
  std::optional<Recording> held_out;
  if (!o.validate_file.empty()) held_out = LoadRecording(o.validate_file, "--validate", o.pressure_floor_Pa);

  IdentificationOptions options;
  options.unknowns = unknowns;
  options.segment_s = o.segment_s;
  options.sigma_theta_deg = o.sigma_theta_deg.value_or(0.0);
  options.pressure_noise_draws = o.pressure_noise_draws;
  const IdentificationResult result = IdentifyPlant(plant, recording, options);
  if (!result.converged) {
    std::cerr << "famvr: warning: identify: the estimate did not converge (" << result.termination << ")\n";
  }

  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (size_t i = 0; i < unknowns.size(); ++i) {
    const double v = result.value[i], se = result.std_error[i];
    const std::string name(UnknownName(unknowns[i]));
    bool identifiable = true;
    for (const std::string& w : result.warnings) identifiable = identifiable && w.find(name) == std::string::npos;
    parameters[name] = {{"value", v},
                        {"std_error", NumberOrNull(se)},
                        {"low", NumberOrNull(v - 1.96 * se)},
                        {"high", NumberOrNull(v + 1.96 * se)},
                        {"std_error_white_noise", NumberOrNull(std::sqrt(result.covariance_white(i, i)))},
                        {"identifiable", identifiable}};
  }
  for (const std::string& w : result.warnings) std::cerr << "famvr: warning: identify: " << w << "\n";
  nlohmann::ordered_json held = nlohmann::ordered_json::object();
  for (int i = 0; i < kUnknownCount; ++i) {
    bool estimated = false;
    for (Unknown u : unknowns) estimated = estimated || static_cast<int>(u) == i;
    if (!estimated) held[std::string(UnknownName(static_cast<Unknown>(i)))] = result.all[i];
  }
  nlohmann::ordered_json names = nlohmann::ordered_json::array(), matrix = nlohmann::ordered_json::array();
  for (size_t i = 0; i < unknowns.size(); ++i) {
    names.push_back(std::string(UnknownName(unknowns[i])));
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (size_t j = 0; j < unknowns.size(); ++j) row.push_back(NumberOrNull(result.correlation(i, j)));
    matrix.push_back(row);
  }
  nlohmann::ordered_json out = {
      {"parameters", parameters},
      {"held", held},
      {"correlation", {{"names", names}, {"matrix", matrix}}},
      {"interval",
       "value +- 1.96 std_error (95 %); std_error from the covariance s^2 (J^T J)^-1 (the angle noise, "
       "sigma_theta estimated from the residuals; std_error_white_noise alone) plus the measured pressures' "
       "noise propagated to q (sigma_P_propagated_Pa, 100 Monte Carlo draws of the linearized estimate; "
       "docs/model.md X31)"},
      {"sigma_P_propagated_Pa", result.sigma_p_pa},
      {"warnings", result.warnings},
      {"residual_rms_deg", result.residual_rms_deg},
      {"sigma_theta_estimate_deg", NumberOrNull(result.sigma_theta_estimate_deg)},
      {"continuity_gap_rms_deg", result.continuity_gap_rms_deg},
      {"samples", recording.samples()},
      {"segments", result.segments},
      {"segment_s", o.segment_s},
      {"iterations", result.iterations},
      {"converged", result.converged},
      {"termination", result.termination},
      {"pressure_floor_Pa", recording.pressure_floor_pa},
      {"pressure_noise_estimate_Pa", recording.pressure_noise_estimate_pa},
      {"recording", o.recording_file}};

  std::string residuals = "t_s,theta_measured_deg,theta_model_deg,residual_deg\n";
  CommandRun run;
  Table residual_table{.name = "residuals"};
  std::vector<double> t, measured, model, residual;
  for (size_t k = 0; k < recording.samples(); ++k) {
    const double m = recording.theta_rad[k] * kRadToDeg, f = result.model_theta_deg[k];
    residuals += FormatNumber(recording.t_s[k]) + "," + FormatNumber(m) + "," + FormatNumber(f) + "," +
                 FormatNumber(f - m) + "\n";
    if (in_memory) {
      t.push_back(recording.t_s[k]);
      measured.push_back(m);
      model.push_back(f);
      residual.push_back(f - m);
    }
  }
  residual_table.columns = {{.name = "t_s", .numbers = t},
                            {.name = "theta_measured_deg", .numbers = measured},
                            {.name = "theta_model_deg", .numbers = model},
                            {.name = "residual_deg", .numbers = residual}};
  run.tables.push_back(std::move(residual_table));
  std::string validation_csv;
  if (held_out) {
    ReplayPlant identified = plant;
    identified.resistive_from_unknowns = result.resistive_from_unknowns;
    const ValidationResult v = PredictRecording(identified, *held_out, result.all, o.segment_s);
    out["validation"] = {{"recording", o.validate_file},
                         {"samples", held_out->samples()},
                         {"rmse_deg", v.rmse_deg},
                         {"fit_percent", NumberOrNull(v.fit_percent)}};
    validation_csv = "t_s,theta_measured_deg,theta_model_deg\n";
    Table table{.name = "validation"};
    std::vector<double> vt, vm, vf;
    for (size_t k = 0; k < held_out->samples(); ++k) {
      const double m = held_out->theta_rad[k] * kRadToDeg;
      validation_csv +=
          FormatNumber(held_out->t_s[k]) + "," + FormatNumber(m) + "," + FormatNumber(v.model_theta_deg[k]) + "\n";
      if (in_memory) {
        vt.push_back(held_out->t_s[k]);
        vm.push_back(m);
        vf.push_back(v.model_theta_deg[k]);
      }
    }
    table.columns = {{.name = "t_s", .numbers = vt},
                     {.name = "theta_measured_deg", .numbers = vm},
                     {.name = "theta_model_deg", .numbers = vf}};
    run.tables.push_back(std::move(table));
  }
  out["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json files = {{"--study", ProvenanceJsonFile(o.study_file, study)},
                          {"--recording", ProvenanceTextFile(o.recording_file)}};
  if (held_out) files["--validate"] = ProvenanceTextFile(o.validate_file);
  out["provenance"] =
      Provenance({{"estimate", o.estimate},
                  {"segment_s", o.segment_s},
                  {"sigma_theta_deg", o.sigma_theta_deg ? nlohmann::json(*o.sigma_theta_deg) : nlohmann::json()},
                  {"pressure_floor_Pa", o.pressure_floor_Pa ? nlohmann::json(*o.pressure_floor_Pa) : nlohmann::json()},
                  {"pressure_noise_draws", o.pressure_noise_draws}},
                 files);
  folder.Write("identified.json", out.dump(2) + "\n");
  folder.Write("residuals.csv", residuals);
  if (held_out) folder.Write("validation.csv", validation_csv);

  std::ostringstream line;
  line << "famvr: identify: " << recording.samples() << " samples, " << result.segments << " segments, "
       << result.iterations << " iterations; residual RMS " << result.residual_rms_deg << " deg";
  for (size_t i = 0; i < unknowns.size(); ++i) {
    line << "; " << UnknownName(unknowns[i]) << " = " << result.value[i] << " +- " << 1.96 * result.std_error[i];
  }
  if (out.contains("validation")) line << "; held-out fit " << out["validation"]["fit_percent"] << " %";
  std::cerr << line.str() << "\n";
  run.summary = nlohmann::json::parse(out.dump());
  run.summary.erase("provenance");
  run.print = true;
  return run;
}

IdentificationPartOutput RunIdentificationPart(const std::string& truth_study, const std::string& nominal_study,
                                               const std::string& dir, int pressure_noise_draws) {
  // Two synthetic recordings of the true plant (500 Hz, 0.02 deg, 500 Pa; seeds 1 and 2, fixed
  // as in the README example: not chosen), the estimate on the first, the second held out.
  IdentificationPartOutput out;
  const auto record = [&](const std::string& run, const std::string& name, std::uint64_t seed) {
    SimulateOptions s;
    s.study_file = truth_study;
    s.run = run;
    s.out_dir = dir + "/truth_" + run;
    s.every = 10;
    s.record_file = dir + "/" + name;
    s.sample_rate_hz = 500.0;
    s.sigma_theta_deg = 0.02;
    s.sigma_p_pa = 500.0;
    s.seed = seed;
    s.progress = false;
    const nlohmann::json r = RunSimulate(s);
    out.files.push_back(s.record_file);
    out.files.push_back(r.at("summary"));
    for (const nlohmann::json& run_entry : r.at("runs")) out.files.push_back(run_entry.at("csv"));
  };
  record("lift", "recording.csv", 1);
  record("heldout", "heldout.csv", 2);
  // The truth, read from the true study: its arm's load and damping, and s_eps as the ratio of
  // its free strain to the nominal actuator's (at 300 kPa; the truth scales eps_fit uniformly).
  const auto config_of = [](const std::string& file) {
    const nlohmann::json study = ResolveStudyReferences(ReadJsonFile(file), file);
    return ParseSimulationConfig(ExpandRuns(study, file).front().spec, file);
  };
  const SimulationConfig truth = config_of(truth_study), nominal = config_of(nominal_study);
  const nlohmann::ordered_json truth_values = {{"arm.M_ext_kg", truth.arm.M_ext_kg},
                                               {"arm.b_damping_N_s_per_m", truth.arm.b_damping_N_s_per_m},
                                               {"s_eps", truth.truth.FreeStrain(3e5) / nominal.truth.FreeStrain(3e5)}};
  OutputFolder folder(dir);
  out.files.push_back(folder.Write(
      "truth.json",
      nlohmann::ordered_json({{"truth", truth_values}, {"study", truth_study}, {"nominal_study", nominal_study}})
              .dump(2) +
          "\n"));
  IdentifyOptions o;
  o.study_file = nominal_study;
  o.recording_file = dir + "/recording.csv";
  o.validate_file = dir + "/heldout.csv";
  o.estimate = "arm.M_ext_kg,arm.b_damping_N_s_per_m,s_eps";
  o.pressure_noise_draws = pressure_noise_draws;
  o.out_dir = dir;
  const CommandRun run = RunIdentify(o, folder, false);
  for (const char* f : {"identified.json", "residuals.csv", "validation.csv"}) out.files.push_back(dir + "/" + f);
  out.summary = run.summary;
  out.summary.erase("warnings");
  out.summary["truth"] = truth_values;
  return out;
}

const Command<IdentifyOptions>& IdentifyCommand() {
  using O = IdentifyOptions;
  static const Command<O> command{
      {.name = "identify",
       .python = "identify",
       .description =
           "Identify the plant from a recorded lift (docs/model.md section 18): the measured pressures drive the\n"
           "study's arm and actuator (E1-E5, X30); multiple shooting with Ceres (X31) estimates the listed unknowns\n"
           "with standard errors and 95 % intervals. Writes DIR/identified.json, DIR/residuals.csv and, with\n"
           "--validate, the held-out prediction DIR/validation.csv (RMSE, NRMSE fit %)."},
      {
          StudyRow(&O::study_file, &O::study, false, "study file (JSON): the nominal plant and actuator, one run"),
          {{.flag = "--recording",
            .python = "recording",
            .help = "recorded lift (CSV): t_s, theta_deg, P_plus_1_Pa..P_plus_N_Pa, P_minus_1_Pa.. (kPa, bar, psi too)",
            .required = true,
            .path = true},
           &O::recording_file},
          {{.flag = "--estimate",
            .python = "estimate",
            .help = "comma-separated unknowns: arm.M_ext_kg, arm.m_arm_kg, arm.b_damping_N_s_per_m, arm.tau_c_N_m, "
                    "theta_offset_deg, s_F, s_eps, resistive.k0_N, resistive.k1_N_per_Pa, resistive.delta_c, "
                    "resistive.kc_N (section 17, fixed-end bundles)",
            .required = true},
           &O::estimate},
          OutRow(&O::out_dir, "output folder (created)"),
          {{.flag = "--validate",
            .python = "validate",
            .help = "held-out recording (CSV) to predict by single shooting",
            .path = true},
           &O::validate_file},
          {{.flag = "--segment-s",
            .python = "segment_s",
            .help = "multiple-shooting segment length T_seg",
            .unit = "s",
            .range = NumericRange{0.0, 1e5, true}},
           &O::segment_s},
          {{.flag = "--sigma-theta-deg",
            .python = "sigma_theta_deg",
            .help = "angle noise sigma_theta of the weights (default 0.02 deg; the covariance uses the residuals' "
                    "estimate either way)",
            .unit = "deg",
            .range = NumericRange{0.0, 90.0, true}},
           &O::sigma_theta_deg},
          {{.flag = "--pressure-floor-pa",
            .python = "pressure_floor_Pa",
            .help = "readings at or below it count as 0 (default: 4 x the RMS of the negative readings)",
            .unit = "Pa",
            .range = NumericRange{0.0, 1e8}},
           &O::pressure_floor_Pa},
          {{.flag = "--pressure-noise-draws",
            .python = "pressure_noise_draws",
            .help = "Monte Carlo draws (antithetic pairs) propagating the pressure readings' noise to the covariance "
                    "(0: the angle noise only)",
            .range = NumericRange{0, 100000}},
           &O::pressure_noise_draws},
      }};
  return command;
}

CommandEntry IdentifyEntry() {
  return MakeEntry<IdentifyOptions>(IdentifyCommand(), [](const IdentifyOptions& o, const RunContext& c) {
    OutputFolder folder = c.in_memory && o.out_dir.empty() ? OutputFolder::InMemory() : OutputFolder(o.out_dir);
    if (c.in_memory) folder.KeepCopies();
    CommandRun run = RunIdentify(o, folder, c.in_memory);
    run.files = std::move(folder.files());
    return run;
  });
}

}  // namespace famvr::commands
