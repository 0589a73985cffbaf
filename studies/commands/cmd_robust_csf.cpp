// famvr robust-csf: the chatter probability versus c_SF over plants drawn from a fit's
// uncertainty and the robust c_SF (docs/model.md sections 14-15, X11, X17, X18;
// studies/uncertainty/robust_csf.h), with the cost in IAE and efficiency next to c_SF = 1
// and the deterministic tune-csf answer.

#include <cmath>
#include <iostream>
#include <memory>

#include "studies/commands/command_list.h"
#include "studies/commands/uncertainty_runs.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/uncertainty/robust_csf.h"

namespace famvr::commands {

namespace {

nlohmann::ordered_json PointJson(const ChatterAtCsf* p) {
  if (p == nullptr) return nullptr;
  return {{"c_SF", p->c_SF},
          {"draws", p->draws},
          {"chatter_draws", p->chatter},
          {"p_chatter", p->p_chatter.p},
          {"p_low", p->p_chatter.low},
          {"p_high", p->p_chatter.high},
          {"p_upper_cp", p->p_upper_cp},
          {"pairs", p->runs},
          {"chatter_pairs", p->chatter_runs},
          {"mean_IAE_rad_s", NumberOrNull(p->mean_IAE_rad_s)},
          {"mean_efficiency", NumberOrNull(p->mean_efficiency)},
          {"mean_E_in_J", NumberOrNull(p->mean_E_in_J)}};
}

}  // namespace

nlohmann::json RunRobustCsf(const RobustCsfCommandOptions& c, OutputFolder& folder) {
  const bool root = MpiSession::is_root();
  std::ostream& log = RootLog();
  const nlohmann::json study =
      c.resolved_study ? *c.resolved_study : ResolveStudyReferences(ReadJsonFile(c.study_file), c.study_file);
  RobustCsfOptions options = ParseRobustCsfStudy(study, c.study_file);
  if (c.draws) {
    if (*c.draws <= 0) throw InputError("--draws must be >= 1, got " + std::to_string(*c.draws));
    options.draws = *c.draws;
    options.draws_name = "--draws";
  }
  if (c.alpha) {
    if (!(*c.alpha > 0.0 && *c.alpha < 1.0))
      throw InputError("--alpha must be in (0, 1), got " + FormatNumber(*c.alpha));
    options.alpha = *c.alpha;
  }
  const std::string fit_file = c.fit_file ? *c.fit_file : options.fit_file.value_or("");
  if (fit_file.empty()) {
    throw InputError(c.study_file + ": no fit: pass --fit FIT.json or set robust_csf.fit (famvr fit's output)");
  }
  const FitDistribution fit = FitDistribution::Load(fit_file, options.study_actuator);
  options.out_dir = c.out_dir;
  options.threads = c.threads > 0 ? c.threads : DefaultSweepThreads();
  options.resume = c.resume;
  options.progress = root;
  options.progress_terminal = ProgressReporter::StderrIsTerminal();
  if (root && !folder.in_memory()) EnsureDirectory(c.out_dir);
  log << "famvr: robust-csf: " << options.draws << " draws of " << fit_file << " (" << fit.dimension()
      << " coefficients) x " << options.set.size() << " trajectories x " << options.c_SF_grid.size()
      << " c_SF values (+ 1 and the deterministic answer), alpha " << options.alpha << ", on " << options.threads
      << " threads\n";
  const RobustCsfSummary s = ComputeRobustCsf(fit, options);
  const std::string warning = s.draw_stats.Warning(fit_file);
  if (!warning.empty()) log << "famvr: robust-csf: " << warning << "\n";
  if (!root) return {};

  // X17: the trials are the draws; per trajectory, its fraction and interval over the same draws beside.
  std::string csv =
      "c_SF,p_chatter,p_low,p_high,p_upper_cp,mean_IAE_rad_s,mean_efficiency,draws,chatter_draws,"
      "max_p_chatter_trajectory,max_p_chatter_trajectory_low,max_p_chatter_trajectory_high,pairs,chatter_pairs,"
      "in_grid\n";
  nlohmann::ordered_json curve = nlohmann::ordered_json::array();
  for (const ChatterAtCsf& p : s.points) {
    const TrajectoryRisk* worst = nullptr;  // the trajectory that chatters on most draws at this c_SF
    nlohmann::ordered_json per_trajectory = nlohmann::ordered_json::array();
    for (const TrajectoryRisk& t : s.trajectories) {
      if (t.c_SF != p.c_SF) continue;
      if (worst == nullptr || t.chatter > worst->chatter) worst = &t;
      per_trajectory.push_back({{"member", t.member},
                                {"trajectory", t.member_text},
                                {"chatter_draws", t.chatter},
                                {"p_chatter", t.p_chatter.p},
                                {"p_low", t.p_chatter.low},
                                {"p_high", t.p_chatter.high}});
    }
    const ProportionInterval w = worst != nullptr ? worst->p_chatter : WilsonInterval(0, 0);
    csv += FiniteNumberText(p.c_SF) + "," + FiniteNumberText(p.p_chatter.p) + "," + FiniteNumberText(p.p_chatter.low) +
           "," + FiniteNumberText(p.p_chatter.high) + "," + FiniteNumberText(p.p_upper_cp) + "," +
           FiniteNumberText(p.mean_IAE_rad_s) + "," + FiniteNumberText(p.mean_efficiency) + "," +
           std::to_string(p.draws) + "," + std::to_string(p.chatter) + "," + FiniteNumberText(w.p) + "," +
           FiniteNumberText(w.low) + "," + FiniteNumberText(w.high) + "," + std::to_string(p.runs) + "," +
           std::to_string(p.chatter_runs) + "," + (p.in_grid ? "1" : "0") + "\n";
    nlohmann::ordered_json j = PointJson(&p);
    j["in_grid"] = p.in_grid;
    j["by_trajectory"] = per_trajectory;
    curve.push_back(j);
  }
  std::string by_trajectory =
      "member,trajectory,scheme,duration_s,c_SF,draws,chatter_draws,p_chatter,p_chatter_low,p_chatter_high,crossings,"
      "crossing_strains,p_static_jump_up,p_static_low,p_static_high\n";
  nlohmann::ordered_json lifts = nlohmann::ordered_json::array();
  for (const TrajectoryRisk& t : s.trajectories) {
    std::string strains;
    nlohmann::ordered_json crossings = nlohmann::ordered_json::array();
    for (const LiftCrossing& x : t.crossings) {
      if (!strains.empty()) strains += ';';  // (not ";" + text: GCC 12's false -Wrestrict, PR 105329)
      strains += FormatNumber(x.strain);
      crossings.push_back(
          {{"from", x.from_state}, {"to", x.from_state + 1}, {"theta_deg", x.theta_deg}, {"strain", x.strain}});
    }
    const bool any = !t.crossings.empty();
    by_trajectory += std::to_string(t.member) + ",\"" + t.member_text + "\"," + t.scheme + "," +
                     FiniteNumberText(t.duration_s) + "," + FiniteNumberText(t.c_SF) + "," + std::to_string(t.draws) +
                     "," + std::to_string(t.chatter) + "," + FiniteNumberText(t.p_chatter.p) + "," +
                     FiniteNumberText(t.p_chatter.low) + "," + FiniteNumberText(t.p_chatter.high) + "," +
                     std::to_string(t.crossings.size()) + "," + strains + "," +
                     (any ? FiniteNumberText(t.p_static_jump_up.p) : "nan") + "," +
                     (any ? FiniteNumberText(t.p_static_jump_up.low) : "nan") + "," +
                     (any ? FiniteNumberText(t.p_static_jump_up.high) : "nan") + "\n";
    lifts.push_back({{"member", t.member},
                     {"trajectory", t.member_text},
                     {"scheme", t.scheme},
                     {"duration_s", t.duration_s},
                     {"c_SF", t.c_SF},
                     {"draws", t.draws},
                     {"chatter_draws", t.chatter},
                     {"p_chatter", t.p_chatter.p},
                     {"p_chatter_low", t.p_chatter.low},
                     {"p_chatter_high", t.p_chatter.high},
                     {"crossings", crossings},
                     {"p_static_jump_up", any ? NumberOrNull(t.p_static_jump_up.p) : nullptr},
                     {"p_static_low", any ? NumberOrNull(t.p_static_jump_up.low) : nullptr},
                     {"p_static_high", any ? NumberOrNull(t.p_static_jump_up.high) : nullptr}});
  }
  const CsfPoint& det = s.deterministic;
  const nlohmann::ordered_json out = {
      {"definition",
       "X17/X18: plants drawn from the fit (X11), controller on the nominal fit x c_SF; the trials are the draws: a "
       "draw chatters when any trajectory of the set chatters on it; p_chatter = chatter_draws / draws with its "
       "Wilson 95 % interval [p_low, p_high] and its one-sided 95 % Clopper-Pearson upper bound p_upper_cp; "
       "robust_c_SF = the smallest grid c_SF whose p_upper_cp <= alpha, and at every larger grid c_SF; all c_SF on "
       "the same draws; by_trajectory: each trajectory's own fraction of the draws and its Wilson interval; pairs "
       "and chatter_pairs count (draw, trajectory) runs, which are not independent trials"},
      {"inputs",
       {{"study", c.study_file},
        {"fit", fit_file},
        {"fit_dimension", fit.dimension()},
        {"draws", options.draws},
        {"seed", options.seed},
        {"alpha", options.alpha},
        {"c_SF_grid", options.c_SF_grid},
        {"trajectories", options.set.size()},
        {"tolerance", options.tolerance}}},
      {"robust_c_SF", s.found ? NumberOrNull(s.robust_c_SF) : nullptr},
      {"found", s.found},
      {"provenance",
       Provenance({{"study", study}, {"fit", fit_file}},
                  {{"--study", ProvenanceJsonFile(c.study_file, study)}, {"--fit", ProvenanceTextFile(fit_file)}})},
      {"monotone", s.monotone},
      {"at_robust_c_SF", s.found ? PointJson(s.At(s.robust_c_SF)) : nullptr},
      {"at_c_SF_1", PointJson(s.At(1.0))},
      {"deterministic",
       {{"method", "famvr tune-csf on the nominal plant (bisection, chatter-free on every trajectory)"},
        {"c_SF", det.chatter_free_in_range ? NumberOrNull(det.required_c_SF) : nullptr},
        {"chatter_free_in_range", det.chatter_free_in_range},
        {"nominal_mean_IAE_rad_s", NumberOrNull(det.at_required.mean_IAE_rad_s)},
        {"nominal_mean_efficiency", NumberOrNull(det.at_required.mean_efficiency)},
        {"over_draws", det.chatter_free_in_range ? PointJson(s.At(det.required_c_SF)) : nullptr}}},
      {"draws_accepted", s.draw_stats.accepted},
      {"draws_rejected", s.draw_stats.rejected},
      {"rejection_rate", s.draw_stats.rejection_rate()},
      {"rejection_shift", s.draw_shift.ToJson()},
      {"curve", curve},
      {"lifts", lifts},
      {"simulations", s.simulations},
      {"simulations_resumed", s.simulations_resumed},
      {"threads", options.threads},
      {"ranks", s.sweep.ranks},
      {"wall_s", s.wall_s}};
  folder.Write("chatter_vs_csf.csv", csv);
  folder.Write("chatter_by_trajectory.csv", by_trajectory);
  folder.Write("robust_csf.json", out.dump(2) + "\n");
  log << "famvr: " << s.BriefReport() << "\n";
  if (!s.found) {
    log << "famvr: robust-csf: even c_SF = " << options.c_SF_grid.back()
        << " has a Clopper-Pearson upper bound above alpha = " << options.alpha
        << " (robust_c_SF null): widen the range or add draws\n";
  }
  log << "famvr: robust-csf: wrote " << c.out_dir
      << "/robust_csf.json, chatter_vs_csf.csv, chatter_by_trajectory.csv\n";
  return {
      {"json", c.out_dir + "/robust_csf.json"},
      {"csv", c.out_dir + "/chatter_vs_csf.csv"},
      {"by_trajectory_csv", c.out_dir + "/chatter_by_trajectory.csv"},
      {"runs_csv", c.out_dir + "/runs/results.csv"},
      {"runs_json", c.out_dir + "/runs/results.json"},
      {"robust_c_SF", s.found ? nlohmann::json(s.robust_c_SF) : nlohmann::json(nullptr)},
      {"deterministic_c_SF", det.chatter_free_in_range ? nlohmann::json(det.required_c_SF) : nlohmann::json(nullptr)},
      {"simulations", s.simulations},
      {"wall_s", s.wall_s}};
}

const Command<RobustCsfCommandOptions>& RobustCsfCommand() {
  using O = RobustCsfCommandOptions;
  static const Command<O> command{
      {.name = "robust-csf",
       .python = "robust_csf",
       .description =
           "Chatter probability versus c_SF over plants drawn from a fit's uncertainty (docs/model.md, X11, X17),\n"
           "the controller on the nominal fit; the trials are the draws (a draw chatters when any trajectory does);\n"
           "the robust c_SF (X18: smallest c_SF whose one-sided 95 % Clopper-Pearson upper bound is <= alpha) and its "
           "cost in IAE and efficiency next to c_SF = 1 and the deterministic tune-csf answer.\n"
           "Parallel, resumable (--resume), on MPI like famvr sweep. Writes DIR/robust_csf.json,\n"
           "DIR/chatter_vs_csf.csv, DIR/chatter_by_trajectory.csv and the runs in DIR/runs/."},
      {
          StudyRow(&O::study_file, &O::resolved_study, true,
                   "study file (JSON with a \"robust_csf\" object; see README)"),
          {{.flag = "--fit",
            .python = "fit",
            .help = "fit file with covariance (famvr fit's output); overrides robust_csf.fit",
            .path = true},
           &O::fit_file},
          OutRow(&O::out_dir, "output folder (created)"),
          {{.flag = "--draws", .python = "draws", .help = "draws of the fit (overrides robust_csf.draws)"}, &O::draws},
          {{.flag = "--alpha",
            .python = "alpha",
            .help = "target upper bound of the chatter probability (overrides robust_csf.alpha)",
            .unit = "-"},
           &O::alpha},
          ThreadsRow(&O::threads),
          {{.flag = "--resume",
            .python = "resume",
            .help = "continue an interrupted run (DIR/runs/results.partial.csv)"},
           &O::resume},
      }};
  return command;
}

CommandEntry RobustCsfEntry() {
  return MakeEntry<RobustCsfCommandOptions>(
      RobustCsfCommand(), [](const RobustCsfCommandOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunRobustCsf(o, f); });
      });
}

}  // namespace famvr::commands
