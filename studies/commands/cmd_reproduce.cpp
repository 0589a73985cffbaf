// famvr reproduce: every figure and table of the reference study as data (docs/model.md
// section 11, use 2), in-process, through the same run functions the individual
// commands use (studies/commands/command_runs.h): the fit of the synthetic
// characterization set, the sensitivity comparison (section 8), Figures 6-9 and
// Table 2 (section 9), Figure 10 (section 10), plus the anchors of section 3.
// Each part writes into its own folder; OUT/manifest.json records the inputs, the
// famvr version and git commit, the wall time per part and every file produced.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "core/recruitment.h"
#include "core/units.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/study_output.h"
#include "studies/commands/uncertainty_runs.h"
#include "studies/gsa/gsa_run.h"
#include "studies/io/actuator_file.h"
#include "studies/io/arm_file.h"
#include "studies/io/atomic_file.h"
#include "studies/io/input_file.h"
#include "studies/io/install_paths.h"
#include "studies/io/json_fields.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/simulation_sweep.h"

namespace famvr::commands {

namespace {

struct ReproduceOptions {
  std::string out_dir;
  bool quick = false;
  std::string actuator_file = DefaultActuatorFile();
  std::string arm_file = DefaultArmFile();
  std::string characterization_file = DataPath("latex_characterization.csv");
  std::string fig10_study = StudiesDirectoryOrHint() + "/fig10.json";
  std::string fig11_study = StudiesDirectoryOrHint() + "/fig11.json";
  std::string csf_study = StudiesDirectoryOrHint() + "/tune_csf.json";
  std::string gsa_study = StudiesDirectoryOrHint() + "/gsa_lift.json";
  std::string unequal_study = StudiesDirectoryOrHint() + "/unequal_units.json";
  std::string robust_csf_study = StudiesDirectoryOrHint() + "/robust_csf.json";
  // Resistive forces of compressed MUs (docs/model.md section 17, issue 30).
  std::string fixed_end_actuator_file = DataPath("latex_fam_fixed_end.json");
  std::string resistive_fig10_study = StudiesDirectoryOrHint() + "/resistive_fig10.json";
  std::string resistive_fig11_study = StudiesDirectoryOrHint() + "/resistive_fig11.json";
  std::string identify_truth_study = StudiesDirectoryOrHint() + "/identify_truth.json";
  std::string identify_nominal_study = StudiesDirectoryOrHint() + "/identify_nominal.json";
  int threads = 0;  ///< sweep threads (0: OMP_NUM_THREADS or all cores)
};

/// An input file's identity in the manifest: path, size and FNV-1a 64 of its bytes (identifies the
/// input that produced the outputs). A missing or unreadable input names its path (the
/// FAMVR_DATA_DIR / FAMVR_STUDIES_DIR defaults included).
nlohmann::json InputRecord(const std::string& path) {
  const std::string bytes = ReadInputFile(path);
  return {{"file", path}, {"bytes", bytes.size()}, {"fnv1a64", Fnv1a64Hex(bytes)}};
}

/// One part of the reproduction: its folder under OUT and the function that fills it.
/// `run` returns the files it wrote (paths as the run functions return them) and a summary.
struct PartOutput {
  std::vector<std::string> files;
  nlohmann::json summary = nlohmann::json::object();
};
struct Part {
  std::string name;         ///< folder under OUT
  std::string description;  ///< what of the study it reproduces
  nlohmann::json settings;  ///< the options it ran with
  std::function<PartOutput(const std::string& dir)> run;
};

std::string Relative(const std::string& path, const std::string& out_dir) {
  return std::filesystem::relative(std::filesystem::path(path), std::filesystem::path(out_dir)).generic_string();
}

/// Anchors of docs/model.md section 3 computed with the engine: blocked force at P_sys, the
/// no-load rotation eps_fit(P_sys) l0 / r_pulley, the fully recruited bundle force at eps = 0.15.
PartOutput RunAnchors(const ReproduceOptions& o, const std::string& dir) {
  const ActuatorData actuator = LoadActuatorFile(o.actuator_file);
  const ArmData arm = LoadArmFile(o.arm_file);
  // The anchors are published at P_sys = 600 kPa for a 3-MU bundle (docs/model.md sections 3, 5).
  constexpr double p_sys = 600e3;
  constexpr int units = 3;
  const Actuator& a = actuator.actuator;
  BundleSpec spec;
  spec.scheme = RecruitmentScheme::kBatch;
  spec.units = units;
  spec.supply_pressure_pa = p_sys;
  constexpr double kStrain = 0.15;
  // A desired force beyond the bundle's reach recruits every MU at P_sys (E23, E24).
  const BundleCommand full = CommandBundle(a, spec, 1e9, kStrain);
  struct Anchor {
    std::string quantity, unit;
    double study;     ///< published value
    double model_md;  ///< docs/model.md's value with its fits ("with the fits above")
    double computed;  ///< this engine
  };
  const std::vector<Anchor> anchors = {
      {"blocked force of one FAM at 600 kPa", "N", 371.0, 371.0, a.BlockedForce(p_sys)},
      {"maximum no-load rotation at 600 kPa (eps_fit l0 / r_pulley)", "deg", 46.84, 46.84,
       a.FreeStrain(p_sys) * a.geometry().l0_m / arm.arm.r_pulley_m * kRadToDeg},
      {"force of a fully recruited 3-MU bundle at 600 kPa, eps = 0.15", "N", 403.7, 403.9,
       BundleForce(a, full, kStrain)},
  };
  std::ostringstream csv;
  csv << "quantity,unit,study,model_md,computed,relative_difference\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const Anchor& x : anchors) {
    const double rel = (x.computed - x.study) / x.study;
    csv << CsvText(x.quantity) << "," << x.unit << "," << CsvNumber(x.study) << "," << CsvNumber(x.model_md) << ","
        << CsvNumber(x.computed) << "," << CsvNumber(rel) << "\n";
    rows.push_back({{"quantity", x.quantity},
                    {"unit", x.unit},
                    {"study", x.study},
                    {"model_md", x.model_md},
                    {"computed", x.computed},
                    {"relative_difference", rel}});
  }
  PartOutput out;
  out.files.push_back(WriteOutput(dir, "anchors.csv", csv.str()));
  out.files.push_back(
      WriteJsonOutput(dir, "anchors.json",
                      {{"inputs", {{"actuator", ActuatorInputJson(o.actuator_file, actuator)}, {"arm", o.arm_file}}},
                       {"anchors", rows}}));
  out.summary = rows;
  return out;
}

/// The sensitivity comparison of section 8 at 300 kPa, eps = 0.15 (one point, written as
/// JSON and CSV) and the (P, eps) grid.
PartOutput RunSensitivityPart(const ReproduceOptions& o, const std::string& dir) {
  PartOutput out;
  SensitivityCliOptions point;
  point.actuator_file = o.actuator_file;
  point.pressure_kPa = 300.0;
  point.strain = 0.15;
  const nlohmann::json p = WriteInto(RunSensitivity, point, point.out_dir);
  out.files.push_back(WriteJsonOutput(dir, "sensitivity_point.json", p));
  std::ostringstream csv;
  csv << "pressure_Pa,strain,quantity,unit,analytic,autodiff,finite_difference\n";
  for (const char* q : {"dF_dkappa_F", "dF_dkappa_eps", "dF_dF_fit", "dF_deps_fit", "dF_dP"}) {
    const nlohmann::json& e = p.at(q);
    csv << CsvNumber(p.at("pressure_Pa").get<double>()) << "," << CsvNumber(p.at("strain").get<double>()) << "," << q
        << "," << CsvText(p.at("field_units").at(q).get<std::string>()) << ","
        << CsvNumber(e.at("analytic").get<double>()) << "," << CsvNumber(e.at("autodiff").get<double>()) << ","
        << CsvNumber(e.at("finite_difference").get<double>()) << "\n";
  }
  out.files.push_back(WriteOutput(dir, "sensitivity_point.csv", csv.str()));

  SensitivityCliOptions grid;
  grid.actuator_file = o.actuator_file;
  grid.grid = true;
  grid.out_dir = dir;
  if (o.quick) {
    grid.pressure_points = 6;
    grid.strain_points = 6;
  }
  const nlohmann::json g = WriteInto(RunSensitivity, grid, grid.out_dir);
  out.files.push_back(g.at("csv"));
  out.files.push_back(g.at("json"));
  const nlohmann::json& eps = p.at("dF_deps_fit");
  const nlohmann::json& f = p.at("dF_dF_fit");
  out.summary = {
      {"pressure_Pa", p.at("pressure_Pa")},
      {"strain", p.at("strain")},
      {"delta_F_10pct_eps_fit_N", 0.1 * p.at("free_strain_fit").get<double>() * eps.at("analytic").get<double>()},
      {"delta_F_10pct_F_fit_N", 0.1 * p.at("blocked_force_fit_N").get<double>() * f.at("analytic").get<double>()},
      {"ratio_eps_to_F_10pct", p.at("ratio_eps_to_F_10pct")},
      {"grid_points", g.at("points")}};
  return out;
}

/// A study's grid coarsened as --quick coarsens Figure 11: 4 durations x 3 of every other counted dimension.
void CoarsenGrid(nlohmann::json& resolved) {
  for (nlohmann::json& dim : resolved.at("space").at("grid")) {
    if (!dim.contains("count")) continue;
    dim["count"] = dim.at("field").get<std::string>() == "trajectory.duration_s" ? 4 : 3;
  }
}

/// Figure 11 (section 10): studies-data/fig11.json through the sweep engine (RunSimulationSweep, as
/// famvr sweep). --quick keeps the study and coarsens its grid to 4 durations x 3 ranges.
/// Resumes an interrupted run of the same study in DIR (results.partial.csv).
PartOutput RunFig11Part(const ReproduceOptions& o, const std::string& dir) {
  nlohmann::json resolved = ResolveStudyReferences(ReadJsonFile(o.fig11_study), o.fig11_study);
  if (o.quick) CoarsenGrid(resolved);
  const SimulationSweepStudy study = ParseSimulationSweepStudy(resolved, o.fig11_study);
  SweepOptions options;
  options.out_dir = dir;
  options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  options.resume = true;  // continues an interrupted run; starts fresh without a partial file
  options.progress_label = "fig11 sweep";
  std::cerr << "famvr: reproduce: fig11: " << study.space.size() << " simulations on " << options.threads << " thread"
            << (options.threads == 1 ? "" : "s") << "\n";
  const SweepResult result = RunSimulationSweep(study, options);
  std::cerr << "famvr: reproduce: fig11: " << result.BriefReport() << "\n";
  PartOutput out;
  out.files = {dir + "/results.csv", dir + "/results.json"};
  out.summary = {{"points", result.table.rows.size()},
                 {"threads", result.threads},
                 {"simulations_per_s", result.simulations_per_s()},
                 {"control_steps_per_s", result.steps_per_s()}};
  return out;
}

/// Bundles of unequal MUs (docs/model.md section 16): every variant of
/// studies-data/unequal_units.json (small first, large first, equal MUs) through the sweep engine
/// into DIR/NAME/ (results.csv, results.json), coarsened by --quick as Figure 11 is, and each
/// variant's transition map (DIR/NAME/transition_map/, its bundle in DIR/NAME/bundle.json).
/// Resumes like the fig11 part.
PartOutput RunUnequalPart(const ReproduceOptions& o, const std::string& dir) {
  const nlohmann::json raw = ReadJsonFile(o.unequal_study);
  const std::vector<SweepStudyVariant> variants = SweepStudyVariants(raw, o.unequal_study);
  if (variants.empty()) throw InputError(o.unequal_study + ": field \"variants\" is missing");
  PartOutput out;
  out.summary = nlohmann::json::array();
  for (const SweepStudyVariant& variant : variants) {
    nlohmann::json resolved = ResolveStudyReferences(variant.study, o.unequal_study);
    if (o.quick) CoarsenGrid(resolved);
    const SimulationSweepStudy study = ParseSimulationSweepStudy(resolved, o.unequal_study);
    SweepOptions options;
    options.out_dir = dir + "/" + variant.name;
    options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
    options.resume = true;
    options.progress_label = "unequal_units " + variant.name;
    std::cerr << "famvr: reproduce: unequal_units: " << variant.name << ": " << study.space.size() << " simulations\n";
    const SweepResult result = RunSimulationSweep(study, options);
    out.files.push_back(options.out_dir + "/results.csv");
    out.files.push_back(options.out_dir + "/results.json");
    // The variant's transition map (Table 2 for its MUs, section 9): the bundle as a --bundle file.
    const std::string bundle_file = options.out_dir + "/bundle.json";
    WriteFileAtomically(bundle_file, resolved.at("bundle").dump(2) + "\n");
    TransitionMapCliOptions tm;
    tm.bundle_file = bundle_file;
    tm.out_dir = options.out_dir + "/transition_map";
    WriteInto(RunTransitionMap, tm, tm.out_dir);
    out.files.push_back(bundle_file);
    out.files.push_back(tm.out_dir + "/transition_map.csv");
    out.files.push_back(tm.out_dir + "/transition_map.json");
    out.summary.push_back({{"variant", variant.name},
                           {"description", variant.description},
                           {"points", result.table.rows.size()},
                           {"simulations_per_s", result.simulations_per_s()}});
  }
  return out;
}

/// Resistive forces of compressed MUs (docs/model.md section 17): a fixed-end bundle of
/// data/latex_fam_fixed_end.json (MODEL.md's EXAMPLE resistive parameters) against a tendon bundle
/// (R = 0, the study's model). DIR/force_strain/{fixed_end,tendon}/ (Figures 8-9's space with the net
/// forces, the free strain per state), DIR/transition_map/{fixed_end_modelled,fixed_end_ignored,tendon}/
/// (Table 2 with the resistance modelled / ignored by the controller), DIR/fig10/ (the Figure 10 lift,
/// studies-data/resistive_fig10.json), DIR/fig11/NAME/ (every variant of studies-data/resistive_fig11.json
/// on the Figure 11 grid, coarsened by --quick) and DIR/resistive.json (the actuator and the folders).
PartOutput RunResistivePart(const ReproduceOptions& o, const std::string& dir) {
  PartOutput out;
  const std::string tendon_bundle = dir + "/tendon_bundle.json";
  WriteFileAtomically(tendon_bundle, nlohmann::json{{"mounting", "tendon"}}.dump(2) + "\n");
  out.files.push_back(tendon_bundle);
  struct Mounting {
    std::string name, bundle_file, resistance;
  };
  const std::vector<Mounting> force_strain = {{"fixed_end", "", "modelled"}, {"tendon", tendon_bundle, "modelled"}};
  for (const Mounting& m : force_strain) {
    ForceStrainCliOptions f;
    f.actuator_file = o.fixed_end_actuator_file;
    f.bundle_file = m.bundle_file;
    f.resistance = m.resistance;
    if (o.quick) f.strain_points = 11;
    f.out_dir = dir + "/force_strain/" + m.name;
    const nlohmann::json r = WriteInto(RunForceStrain, f, f.out_dir);
    out.files.insert(out.files.end(), {r.at("states_csv"), r.at("boundaries_csv"), r.at("json")});
  }
  const std::vector<Mounting> maps = {{"fixed_end_modelled", "", "modelled"},
                                      {"fixed_end_ignored", "", "ignored"},
                                      {"tendon", tendon_bundle, "modelled"}};
  for (const Mounting& m : maps) {
    TransitionMapCliOptions t;
    t.actuator_file = o.fixed_end_actuator_file;
    t.bundle_file = m.bundle_file;
    t.resistance = m.resistance;
    t.out_dir = dir + "/transition_map/" + m.name;
    const nlohmann::json r = WriteInto(RunTransitionMap, t, t.out_dir);
    out.files.insert(out.files.end(), {r.at("json"), r.at("csv")});
  }
  SimulateOptions sim;
  sim.study_file = o.resistive_fig10_study;
  sim.every = 10;
  if (o.quick) sim.duration_s = 2.0;
  sim.out_dir = dir + "/fig10";
  const nlohmann::json fig10 = RunSimulate(sim);
  out.files.push_back(fig10.at("summary"));
  for (const nlohmann::json& run : fig10.at("runs")) out.files.push_back(run.at("csv"));

  const nlohmann::json raw = ReadJsonFile(o.resistive_fig11_study);
  const std::vector<SweepStudyVariant> variants = SweepStudyVariants(raw, o.resistive_fig11_study);
  if (variants.empty()) throw InputError(o.resistive_fig11_study + ": field \"variants\" is missing");
  nlohmann::json sweeps = nlohmann::json::array();
  for (const SweepStudyVariant& variant : variants) {
    nlohmann::json resolved = ResolveStudyReferences(variant.study, o.resistive_fig11_study);
    if (o.quick) CoarsenGrid(resolved);
    const SimulationSweepStudy study = ParseSimulationSweepStudy(resolved, o.resistive_fig11_study);
    SweepOptions options;
    options.out_dir = dir + "/fig11/" + variant.name;
    options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
    options.resume = true;
    options.progress_label = "resistive fig11 " + variant.name;
    const SweepResult result = RunSimulationSweep(study, options);
    out.files.push_back(options.out_dir + "/results.csv");
    out.files.push_back(options.out_dir + "/results.json");
    sweeps.push_back({{"variant", variant.name},
                      {"description", variant.description},
                      {"folder", "fig11/" + variant.name},
                      {"points", result.table.rows.size()},
                      {"simulations_per_s", result.simulations_per_s()}});
  }
  const ActuatorData actuator = LoadActuatorFile(o.fixed_end_actuator_file);
  out.summary = {{"actuator", ActuatorInputJson(o.fixed_end_actuator_file, actuator)},
                 {"force_strain", {"force_strain/fixed_end", "force_strain/tendon"}},
                 {"transition_map",
                  {"transition_map/fixed_end_modelled", "transition_map/fixed_end_ignored", "transition_map/tendon"}},
                 {"fig10", {{"folder", "fig10"}, {"study", o.resistive_fig10_study}}},
                 {"fig11", {{"study", o.resistive_fig11_study}, {"variants", sweeps}}}};
  out.files.push_back(WriteJsonOutput(dir, "resistive.json", out.summary));
  return out;
}

/// The c_SF design curve (section 7): studies-data/tune_csf.json through famvr tune-csf's run function.
/// --quick: s_eps 0.8, 0.9, 1.0, tolerance 0.01, lifts of 2 s only.
PartOutput RunCsfPart(const ReproduceOptions& o, const std::string& dir) {
  TuneCsfCommandOptions c;
  c.study_file = o.csf_study;
  c.out_dir = dir;
  c.threads = o.threads;
  if (o.quick) {
    nlohmann::json resolved = ResolveStudyReferences(ReadJsonFile(o.csf_study), o.csf_study);
    nlohmann::json& tune = resolved.at("tune_csf");
    tune["s_eps"] = {0.8, 0.9, 1.0};
    tune["tolerance"] = 0.01;
    for (nlohmann::json& dim : tune.at("trajectories").at("grid")) {
      if (dim.at("field") == "trajectory.duration_s") dim["values"] = {2.0};
    }
    c.resolved_study = resolved;
  }
  const nlohmann::json r = WriteInto(RunTuneCsf, c, c.out_dir);
  return PartOutput{{r.at("csv"), r.at("json")}, r};
}

/// The uncertainty parts (issue 15): robust_csf, transition_risk and plan on the fit part's fit.
void AddUncertaintyParts(std::vector<Part>& parts, const std::string& fit_file, const std::string& study, bool quick,
                         int threads) {
  for (UncertaintyPart& u : MakeUncertaintyParts(fit_file, study, quick, threads)) {
    parts.push_back({u.name, u.description, u.settings, [run = u.run](const std::string& dir) {
                       const UncertaintyPartOutput r = run(dir);
                       return PartOutput{r.files, r.summary};
                     }});
  }
}

/// Global sensitivity of a lift (issue 14): studies-data/gsa_lift.json through famvr gsa's run
/// function. --quick: N = 8, 200 bootstrap resamples, a 1 s lift.
PartOutput RunGsaPart(const ReproduceOptions& o, const std::string& dir) {
  nlohmann::json resolved = ResolveStudyReferences(ReadJsonFile(o.gsa_study), o.gsa_study);
  if (o.quick) {
    resolved["gsa"]["N"] = 8;
    resolved["gsa"]["bootstrap"] = 200;
    resolved["trajectory"]["duration_s"] = 1.0;
    resolved["trajectory"]["hold_after_s"] = 0.3;
  }
  const GsaStudy study = ParseGsaStudy(resolved, o.gsa_study);
  GsaRunOptions options;
  options.out_dir = dir;
  options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  options.resume = true;  // continues an interrupted run; starts fresh without a partial file
  options.famvr_version = FAMVR_VERSION;
  std::cerr << "famvr: reproduce: gsa_lift: " << study.design_rows() * study.runs.size() << " lifts on "
            << options.threads << " thread" << (options.threads == 1 ? "" : "s") << "\n";
  const GsaRunSummary r = RunGsa(study, options);
  std::cerr << "famvr: reproduce: gsa_lift: " << r.sweep.BriefReport() << "\n" << GsaSummaryText(r.analysis.estimates);
  PartOutput out;
  for (const char* f :
       {"study.json", "design.csv", "results.csv", "results.json", "indices.csv", "convergence.csv", "indices.json"}) {
    out.files.push_back(dir + "/" + f);
  }
  out.summary = {{"lifts", r.sweep.table.rows.size()},
                 {"threads", r.sweep.threads},
                 {"wall_s", r.sweep.wall_s},
                 {"simulations_per_s", r.sweep.simulations_per_s()}};
  return out;
}

std::vector<Part> MakeParts(const ReproduceOptions& o) {
  std::vector<Part> parts;
  parts.push_back(
      {"anchors", "docs/model.md section 3 anchors computed by the engine", {}, [&o](const std::string& dir) {
         return RunAnchors(o, dir);
       }});

  FitCommandOptions fit;
  fit.data_file = o.characterization_file;
  fit.actuator_file = o.actuator_file;
  parts.push_back({"fit",
                   "fit of F_fit / eps_fit to the synthetic characterization set (section 3, use 1)",
                   {{"data", fit.data_file}, {"force_order", fit.force_order}, {"strain_order", fit.strain_order}},
                   [fit](const std::string& dir) {
                     FitCommandOptions f = fit;
                     f.out_file = dir + "/fit.json";
                     const nlohmann::json r = WriteInto(RunFit, f, f.out_file);
                     PartOutput out;
                     out.files = {r.at("json"), r.at("curves_csv"), r.at("residuals_csv")};
                     out.summary = r;
                     return out;
                   }});

  parts.push_back({"sensitivity",
                   "sensitivity comparison at 300 kPa, eps = 0.15 and its (P, eps) grid (section 8)",
                   {{"pressure_kPa", 300},
                    {"strain", 0.15},
                    {"grid_pressure_points", o.quick ? 6 : 23},
                    {"grid_strain_points", o.quick ? 6 : 41}},
                   [&o](const std::string& dir) { return RunSensitivityPart(o, dir); }});

  ControlMapCliOptions cm;
  cm.actuator_file = o.actuator_file;
  if (o.quick) cm.points = 201;
  parts.push_back({"control_map",
                   "Figures 6 (batch) and 7 (orderly): output force vs control signal at eps = 0.15",
                   {{"strain", cm.strain}, {"points", cm.points}, {"c_SF", cm.c_SF}},
                   [cm](const std::string& dir) {
                     ControlMapCliOptions c = cm;
                     c.out_dir = dir;
                     const nlohmann::json r = WriteInto(RunControlMap, c, c.out_dir);
                     return PartOutput{{r.at("csv"), r.at("json")}, r};
                   }});

  TransitionMapCliOptions tm;
  tm.actuator_file = o.actuator_file;
  tm.model_error_grid = true;
  tm.grid_points = o.quick ? 5 : 41;
  parts.push_back({"transition_map",
                   "Table 2: recruitment transitions of batch and orderly x 8 scenarios",
                   {{"strain", tm.strain}, {"c_SF", tm.c_SF}, {"model_error_grid_points", tm.grid_points}},
                   [tm](const std::string& dir) {
                     TransitionMapCliOptions t = tm;
                     t.out_dir = dir;
                     const nlohmann::json r = WriteInto(RunTransitionMap, t, t.out_dir);
                     return PartOutput{{r.at("json"), r.at("csv"), r.at("model_error_csv")}, r.at("rows")};
                   }});

  ForceStrainCliOptions fs;
  fs.actuator_file = o.actuator_file;
  if (o.quick) fs.strain_points = 11;
  parts.push_back({"force_strain",
                   "Figures 8 (batch) and 9 (orderly): force-strain space, gaps and overlaps",
                   {{"strain_points", fs.strain_points}, {"c_SF", fs.c_SF}},
                   [fs](const std::string& dir) {
                     ForceStrainCliOptions f = fs;
                     f.out_dir = dir;
                     const nlohmann::json r = WriteInto(RunForceStrain, f, f.out_dir);
                     return PartOutput{{r.at("states_csv"), r.at("boundaries_csv"), r.at("json")}, r.at("curves")};
                   }});

  SimulateOptions sim;
  sim.study_file = o.fig10_study;
  sim.every = 10;
  if (o.quick) sim.duration_s = 2.0;
  parts.push_back({"fig10",
                   "Figure 10: slow lift 0 -> 42 deg, batch and orderly, three controllers",
                   {{"study", sim.study_file}, {"every", sim.every}, {"duration_s_override", o.quick ? 2.0 : 0.0}},
                   [sim](const std::string& dir) {
                     SimulateOptions s = sim;
                     s.out_dir = dir;
                     const nlohmann::json r = RunSimulate(s);
                     PartOutput out;
                     out.files.push_back(r.at("summary"));
                     for (const nlohmann::json& run : r.at("runs")) out.files.push_back(run.at("csv"));
                     out.summary = r.at("runs");
                     return out;
                   }});

  parts.push_back(
      {"fig11",
       "Figure 11: efficiency and IAE over lift duration x range, batch / orderly / SEMU",
       {{"study", o.fig11_study}, {"grid", o.quick ? "4 durations x 3 ranges x 3 schemes" : "as in the study"}},
       [&o](const std::string& dir) { return RunFig11Part(o, dir); }});

  parts.push_back(
      {"unequal_units",
       "Bundles of unequal MUs: small first, large first and equal MUs on the Figure 11 grid",
       {{"study", o.unequal_study}, {"grid", o.quick ? "4 durations x 3 ranges x 3 schemes" : "as in the study"}},
       [&o](const std::string& dir) { return RunUnequalPart(o, dir); }});
  AddUncertaintyParts(parts, o.out_dir + "/fit/fit.json", o.robust_csf_study, o.quick, o.threads);

  parts.push_back({"csf_design",
                   "c_SF design curve: smallest chatter-free c_SF vs the free-strain error s_eps",
                   {{"study", o.csf_study},
                    {"grid", o.quick ? "s_eps 0.8, 0.9, 1.0; tolerance 0.01; 2 s lifts" : "as in the study"}},
                   [&o](const std::string& dir) { return RunCsfPart(o, dir); }});
  parts.push_back({"gsa_lift",
                   "Global sensitivity (Sobol' indices) of efficiency, IAE and chatter of a lift, batch and orderly",
                   {{"study", o.gsa_study}, {"N", o.quick ? "8 (quick)" : "as in the study"}},
                   [&o](const std::string& dir) { return RunGsaPart(o, dir); }});
  parts.push_back({"resistive",
                   "Resistive forces of compressed MUs (section 17): fixed-end vs tendon bundles, force-strain space, "
                   "Table 2, Figure 10 lift and Figure 11 grid",
                   {{"actuator", o.fixed_end_actuator_file},
                    {"fig10_study", o.resistive_fig10_study},
                    {"fig11_study", o.resistive_fig11_study},
                    {"grid", o.quick ? "4 durations x 3 ranges x 3 schemes; 2 s lift" : "as in the studies"}},
                   [&o](const std::string& dir) { return RunResistivePart(o, dir); }});
  parts.push_back({"identification",
                   "Identification (docs/model.md section 18): a synthetic recording of another plant, estimate, "
                   "held-out prediction",
                   {{"truth_study", o.identify_truth_study},
                    {"nominal_study", o.identify_nominal_study},
                    {"pressure_noise_draws", o.quick ? 10 : 100}},
                   [&o](const std::string& dir) {
                     IdentificationPartOutput r = RunIdentificationPart(
                         o.identify_truth_study, o.identify_nominal_study, dir, o.quick ? 10 : 100);
                     return PartOutput{std::move(r.files), std::move(r.summary)};
                   }});
  return parts;
}

nlohmann::json RunReproduce(const ReproduceOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json inputs = {{"actuator", InputRecord(o.actuator_file)},
                                 {"arm", InputRecord(o.arm_file)},
                                 {"characterization", InputRecord(o.characterization_file)},
                                 {"fig10_study", InputRecord(o.fig10_study)},
                                 {"fig11_study", InputRecord(o.fig11_study)},
                                 {"csf_study", InputRecord(o.csf_study)},
                                 {"gsa_study", InputRecord(o.gsa_study)},
                                 {"unequal_study", InputRecord(o.unequal_study)},
                                 {"robust_csf_study", InputRecord(o.robust_csf_study)},
                                 {"fixed_end_actuator", InputRecord(o.fixed_end_actuator_file)},
                                 {"resistive_fig10_study", InputRecord(o.resistive_fig10_study)},
                                 {"resistive_fig11_study", InputRecord(o.resistive_fig11_study)},
                                 {"identify_truth_study", InputRecord(o.identify_truth_study)},
                                 {"identify_nominal_study", InputRecord(o.identify_nominal_study)}};
  EnsureDirectory(o.out_dir);
  const std::vector<Part> parts = MakeParts(o);
  nlohmann::json manifest = {{"famvr_version", FamvrVersion()},
                             {"git_commit", FamvrGitCommit()},
                             {"provenance", Provenance(inputs)},
                             {"quick", o.quick},
                             {"out_dir", o.out_dir},
                             {"inputs", inputs},
                             {"parts", nlohmann::json::array()},
                             {"files", nlohmann::json::array()}};
  nlohmann::json summary = {{"manifest", o.out_dir + "/manifest.json"}, {"parts", nlohmann::json::array()}};
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    const std::string dir = o.out_dir + "/" + part.name;
    std::cerr << "famvr: reproduce: [" << (i + 1) << "/" << parts.size() << "] " << part.name << ": "
              << part.description << "...\n";
    const auto t0 = std::chrono::steady_clock::now();
    EnsureDirectory(dir);
    const PartOutput out = part.run(dir);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json files = nlohmann::json::array();
    for (const std::string& f : out.files) {
      if (!std::filesystem::is_regular_file(f)) {
        throw std::runtime_error("reproduce: part " + part.name + " did not write " + f);
      }
      files.push_back(Relative(f, o.out_dir));
      manifest["files"].push_back(Relative(f, o.out_dir));
    }
    manifest["parts"].push_back({{"name", part.name},
                                 {"folder", part.name},
                                 {"description", part.description},
                                 {"settings", part.settings},
                                 {"wall_s", wall_s},
                                 {"files", files},
                                 {"summary", out.summary}});
    manifest["total_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Rewritten after every part, so an interrupted run still lists what it finished.
    WriteFileAtomically(o.out_dir + "/manifest.json", manifest.dump(2) + "\n");
    std::cerr << "famvr: reproduce: [" << (i + 1) << "/" << parts.size() << "] " << part.name << ": " << files.size()
              << " files in " << std::fixed << std::setprecision(2) << wall_s << " s\n"
              << std::defaultfloat;
    summary["parts"].push_back({{"name", part.name}, {"wall_s", wall_s}, {"files", files.size()}});
    if (part.name == "anchors" || part.name == "sensitivity") summary[part.name] = out.summary;
  }
  const double total_s = manifest["total_wall_s"];
  std::cerr << "famvr: reproduce: done, " << manifest["files"].size() << " files in " << parts.size() << " parts, "
            << std::fixed << std::setprecision(1) << total_s << " s" << std::defaultfloat << "; manifest " << o.out_dir
            << "/manifest.json\n";
  for (const nlohmann::json& p : summary["parts"]) {
    std::cerr << "  " << std::left << std::setw(16) << p["name"].get<std::string>() << std::right << std::setw(8)
              << std::fixed << std::setprecision(2) << p["wall_s"].get<double>() << " s  " << p["files"] << " files\n"
              << std::defaultfloat;
  }
  summary["total_wall_s"] = total_s;
  return summary;
}

}  // namespace

nlohmann::json RunReproduceCommand(const std::string& out_dir, bool quick, int threads) {
  ReproduceOptions o;
  o.out_dir = out_dir;
  o.quick = quick;
  o.threads = threads;
  return RunReproduce(o);
}

const Command<ReproduceOptions>& ReproduceCommand() {
  using O = ReproduceOptions;
  static const Command<O> command{
      {.name = "reproduce",
       .python = "reproduce",
       .description =
           "Every figure and table of the study as JSON and CSV, one folder per part (anchors, fit, sensitivity,\n"
           "control_map = Figures 6-7, transition_map = Table 2, force_strain = Figures 8-9, fig10, fig11,\n"
           "unequal_units = bundles of unequal MUs (docs/model.md section 16), csf_design = the c_SF design curve, "
           "gsa_lift = Sobol' indices of a lift, resistive = fixed-end vs tendon bundles, section 17) and "
           "OUT/manifest.json (inputs, version, git commit, wall time and "
           "files per part). Plots: reports/plot.py."},
      {
          OutRow(&O::out_dir, "output folder (created), e.g. reports/out"),
          {{.flag = "--quick", .python = "quick", .help = "coarse grids and short runs (seconds; for tests)"},
           &O::quick},
          ThreadsRow(&O::threads, "threads of the Figure 11 sweep and the c_SF curve"),
      }};
  return command;
}

CommandEntry ReproduceEntry() {
  return MakeEntry<ReproduceOptions>(ReproduceCommand(), [](const ReproduceOptions& o, const RunContext&) {
    return CommandRun{.summary = RunReproduce(o)};
  });
}

}  // namespace famvr::commands
