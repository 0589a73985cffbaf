// famvr plan-characterization: the safe c_SF versus the number of lab points and the noise
// (issue 15; studies/uncertainty/characterization_plan.h): synthesize -> fit -> transition
// risk (X19) and, with a robust-csf study, the closed-loop robust c_SF (X18). Deterministic
// under --seed.

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include "studies/commands/command_list.h"
#include "studies/commands/uncertainty_runs.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/io/numeric_field.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/sweep/sweep_space.h"
#include "studies/uncertainty/characterization_plan.h"

namespace famvr::commands {

nlohmann::json RunPlanCharacterization(const PlanCharacterizationCommandOptions& o, OutputFolder& folder) {
  const auto started = std::chrono::steady_clock::now();
  const bool root = MpiSession::is_root();
  if (o.draws <= 0) throw InputError("--draws must be >= 1, got " + std::to_string(o.draws));
  RefuseUnaffordableDraws("--draws", o.draws);
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw InputError("--alpha must be in (0, 1), got " + FormatNumber(o.alpha));
  if (!(o.c_SF_to > o.c_SF_from) || !(o.c_SF_from > 0.0)) {
    throw InputError("--c-sf-to must be above --c-sf-from > 0 (the c_SF range is empty), got " +
                     FormatNumber(o.c_SF_from) + " .. " + FormatNumber(o.c_SF_to));
  }
  if (o.c_SF_count < 2) throw InputError("--c-sf-count must be >= 2");
  for (double s : o.noise_scales) {
    if (!(s >= 0.0) || !std::isfinite(s)) throw InputError("--noise-scales: each must be >= 0, got " + FormatNumber(s));
  }
  if (!(o.lift_deg > 0.0 && o.lift_deg < 90.0))
    throw InputError("--lift-deg must be in (0, 90), got " + FormatNumber(o.lift_deg));
  CharacterizationPlanOptions plan;
  plan.truth = LoadActuatorFile(o.actuator_file);
  plan.points = o.points;
  plan.noise_scales = o.noise_scales;
  plan.force_sigma_n = o.force_sigma_n;
  plan.strain_sigma = o.strain_sigma;
  plan.replicates = o.replicates;
  plan.seed = o.seed;
  plan.fit.force_order = o.force_order;
  plan.fit.strain_order = o.strain_order;
  plan.draws = o.draws;
  plan.student_t = o.draw_distribution == "t";
  plan.c_SF_grid = LinearSpacedValues(o.c_SF_from, o.c_SF_to, o.c_SF_count);
  plan.alpha = o.alpha;
  // The reference lift: the arm file, theta 0 -> --lift-deg (Figure 10's 42 deg crosses two transitions).
  {
    const nlohmann::json lift = {
        {"actuator", o.actuator_file},
        {"arm", o.arm_file},
        {"scheme", "batch"},
        {"controller", {{"scenario", "corrected"}}},
        {"trajectory", {{"theta_start_deg", 0.0}, {"theta_end_deg", o.lift_deg}, {"duration_s", 20.0}}}};
    plan.lift = ParseSimulationConfig(ResolveStudyReferences(lift, o.out_dir + "/plan.json"), "--lift-deg");
  }
  plan.pressure_high_pa = std::min(plan.pressure_high_pa, plan.truth.pressure_max_pa);
  plan.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  plan.out_dir = o.out_dir;
  if (o.study_file) {
    RobustCsfOptions loop =
        ParseRobustCsfStudy(ResolveStudyReferences(ReadJsonFile(*o.study_file), *o.study_file), *o.study_file);
    if (o.closed_loop_draws) loop.draws = *o.closed_loop_draws;
    loop.threads = plan.threads;
    loop.resume = true;  // a cell's sweep continues after an interruption, starts fresh otherwise
    plan.closed_loop = loop;
  }
  if (root && !folder.in_memory()) EnsureDirectory(o.out_dir);
  const std::vector<PlanCell> cells = ComputeCharacterizationPlan(plan);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!root) return {};

  std::string csv =
      "points,noise_scale,force_sigma_N,strain_sigma,replicate,data_seed,fit_valid,rmse_force_N,rmse_strain,rejection_"
      "rate,"
      "static_safe_c_SF,p_jump_up_lift_at_first_c_SF,closed_loop_robust_c_SF,closed_loop_p_chatter_at_1,force_dof,"
      "strain_dof,truly_safe\n";
  std::string risk =
      "points,noise_scale,replicate,c_SF,draws,p_jump_up_lift,p_jump_up_lift_high,p_jump_up_lift_upper_cp\n";
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const PlanCell& c : cells) {
    const double nan = std::nan("");
    // p at c_SF = 1 when the grid has it, else at the grid's first value.
    csv += std::to_string(c.points) + "," + FiniteNumberText(c.noise_scale) + "," +
           FiniteNumberText(c.noise_scale * o.force_sigma_n) + "," + FiniteNumberText(c.noise_scale * o.strain_sigma) +
           "," + std::to_string(c.replicate) + "," + std::to_string(c.data_seed) + "," + (c.fit_valid ? "1" : "0") +
           "," + FiniteNumberText(c.rmse_force_n) + "," + FiniteNumberText(c.rmse_strain) + "," +
           FiniteNumberText(c.draw_stats.rejection_rate()) + "," +
           FiniteNumberText(c.static_found ? c.static_robust_c_SF : nan) + "," +
           FiniteNumberText(c.p_max_jump_up.front()) + "," +
           FiniteNumberText(c.closed_loop ? c.closed_loop_robust_c_SF : nan) + "," +
           FiniteNumberText(c.closed_loop ? c.closed_loop_p_chatter_at_1 : nan) + "," + std::to_string(c.force_dof) +
           "," + std::to_string(c.strain_dof) + "," + (c.static_found ? (c.truly_safe ? "1" : "0") : "nan") + "\n";
    for (size_t i = 0; i < plan.c_SF_grid.size(); ++i) {
      risk += std::to_string(c.points) + "," + FiniteNumberText(c.noise_scale) + "," + std::to_string(c.replicate) +
              "," + FiniteNumberText(plan.c_SF_grid[i]) + "," + std::to_string(o.draws) + "," +
              FiniteNumberText(c.p_max_jump_up[i]) + "," + FiniteNumberText(c.p_max_jump_up_high[i]) + "," +
              FiniteNumberText(c.p_max_jump_up_upper_cp[i]) + "\n";
    }
    rows.push_back({{"points", c.points},
                    {"noise_scale", c.noise_scale},
                    {"replicate", c.replicate},
                    {"data_seed", c.data_seed},
                    {"fit_valid", c.fit_valid},
                    {"rmse_force_N", c.rmse_force_n},
                    {"rmse_strain", c.rmse_strain},
                    {"draws_rejected", c.draw_stats.rejected},
                    {"static_safe_c_SF", c.static_found ? NumberOrNull(c.static_robust_c_SF) : nullptr},
                    {"force_dof", c.force_dof},
                    {"strain_dof", c.strain_dof},
                    {"truly_safe", c.static_found ? nlohmann::ordered_json(c.truly_safe) : nullptr},
                    {"closed_loop_robust_c_SF",
                     c.closed_loop && c.closed_loop_found ? NumberOrNull(c.closed_loop_robust_c_SF) : nullptr},
                    {"closed_loop_dir", c.cell_dir}});
  }
  // X24's calibration per (points, noise).
  const std::vector<PlanCalibration> calibration = CalibrationOf(cells, o.alpha);
  std::string calibration_csv =
      "points,noise_scale,replicates,claims,truly_safe,calibration,calibration_low,calibration_high,target,"
      "below_target,significantly_below\n";
  nlohmann::ordered_json calibration_json = nlohmann::ordered_json::array();
  std::vector<std::string> below;
  for (const PlanCalibration& k : calibration) {
    calibration_csv += std::to_string(k.points) + "," + FiniteNumberText(k.noise_scale) + "," +
                       std::to_string(k.replicates) + "," + std::to_string(k.claims) + "," +
                       std::to_string(k.truly_safe) + "," + FiniteNumberText(k.calibration.p) + "," +
                       FiniteNumberText(k.calibration.low) + "," + FiniteNumberText(k.calibration.high) + "," +
                       FiniteNumberText(1.0 - o.alpha) + "," + (k.below_target ? "1" : "0") + "," +
                       (k.significantly_below ? "1" : "0") + "\n";
    calibration_json.push_back({{"points", k.points},
                                {"noise_scale", k.noise_scale},
                                {"replicates", k.replicates},
                                {"claims", k.claims},
                                {"truly_safe", k.truly_safe},
                                {"calibration", NumberOrNull(k.calibration.p)},
                                {"calibration_low", NumberOrNull(k.calibration.low)},
                                {"calibration_high", NumberOrNull(k.calibration.high)},
                                {"below_target", k.below_target},
                                {"significantly_below", k.significantly_below}});
    if (k.below_target) {
      below.push_back("points " + std::to_string(k.points) + ", noise x " + FormatNumber(k.noise_scale) + ": " +
                      std::to_string(k.truly_safe) + " of " + std::to_string(k.claims) + " truly safe");
    }
  }
  nlohmann::ordered_json out = {
      {"definition",
       "per cell: n synthetic points (one per pressure, equally spaced over [50, 700] kPa) of the actuator with "
       "noise noise_scale x (force_sigma_N, strain_sigma), fitted with covariance; static_safe_c_SF = the smallest "
       "grid c_SF whose one-sided 95 % Clopper-Pearson upper bound of the jump-up probability at the transitions "
       "the reference lift 0 -> lift_deg crosses quasi-statically (X19; the larger of batch and orderly) is <= alpha "
       "there and above, the fit's coefficients drawn from the multivariate t with n - p degrees of freedom per "
       "curve (X24; draw_distribution normal: the normal of X11); truly_safe: the truth as the plant and the fit x "
       "the safe c_SF as the controller give no jump up at those transitions (X24); calibration per (points, "
       "noise): truly safe / replicates with a safe c_SF, Wilson 95 % interval, below_target when < 1 - alpha; "
       "closed_loop_robust_c_SF: famvr robust-csf (X18) with the study"},
      {"inputs",
       {{"actuator", o.actuator_file},
        {"points", o.points},
        {"noise_scales", o.noise_scales},
        {"force_sigma_N", o.force_sigma_n},
        {"strain_sigma", o.strain_sigma},
        {"replicates", o.replicates},
        {"seed", o.seed},
        {"draws", o.draws},
        {"draw_distribution", o.draw_distribution},
        {"c_SF_grid", plan.c_SF_grid},
        {"alpha", o.alpha},
        {"arm", o.arm_file},
        {"lift_deg", o.lift_deg},
        {"force_order", o.force_order},
        {"strain_order", o.strain_order},
        {"study", o.study_file ? nlohmann::ordered_json(*o.study_file) : nullptr}}},
      {"cells", rows},
      {"calibration", calibration_json},
      {"calibration_below_target", below},
      {"wall_s", wall_s}};
  out["provenance"] = Provenance(nlohmann::json(out["inputs"]));
  folder.Write("plan.csv", csv);
  folder.Write("plan_risk.csv", risk);
  folder.Write("plan_calibration.csv", calibration_csv);
  folder.Write("plan.json", out.dump(2) + "\n");
  for (const std::string& b : below) {
    std::cerr << "famvr: plan-characterization: warning: calibration below 1 - alpha = " << FormatNumber(1.0 - o.alpha)
              << " at " << b << " (X24: the safe c_SF is optimistic there)\n";
  }
  std::cerr << "famvr: plan-characterization: " << cells.size() << " cells in " << wall_s << " s; wrote " << o.out_dir
            << "/plan.csv, plan_risk.csv, plan_calibration.csv, plan.json\n";
  return {{"csv", o.out_dir + "/plan.csv"},
          {"risk_csv", o.out_dir + "/plan_risk.csv"},
          {"calibration_csv", o.out_dir + "/plan_calibration.csv"},
          {"json", o.out_dir + "/plan.json"},
          {"cells", cells.size()},
          {"wall_s", wall_s}};
}

const Command<PlanCharacterizationCommandOptions>& PlanCharacterizationCommand() {
  using O = PlanCharacterizationCommandOptions;
  static const Command<O> command{
      {.name = "plan-characterization",
       .python = "plan_characterization",
       .description =
           "How many lab points make a c_SF safe: over point counts x noise levels, synthetic data of the actuator\n"
           "-> famvr fit (with covariance) -> static transition risk (docs/model.md, X19) on a c_SF grid and the\n"
           "static safe c_SF (coefficients drawn from a multivariate t, X24), its calibration against the known\n"
           "truth per (points, noise) (DIR/plan_calibration.csv); with --study (a robust-csf study) also the\n"
           "closed-loop robust c_SF (X18) per cell.\n"
           "Deterministic under --seed. Writes DIR/plan.csv, DIR/plan_risk.csv, DIR/plan_calibration.csv,\n"
           "DIR/plan.json."},
      {
          OutRow(&O::out_dir, "output folder (created)"),
          ActuatorRow(&O::actuator_file, "the actuator the synthetic lab measures"),
          {{.flag = "--points",
            .python = "points",
            .help = "point counts per curve (comma-separated)",
            .range = NumericRange{2, 100000}},
           &O::points},
          {{.flag = "--noise-scales",
            .python = "noise_scales",
            .help = "noise levels, multiples of the sigmas (comma-separated)",
            .unit = "-"},
           &O::noise_scales},
          {{.flag = "--force-sigma-N",
            .python = "force_sigma_N",
            .help = "blocked-force noise at scale 1",
            .unit = "N",
            .range = NumericRange{0.0, 1e300}},
           &O::force_sigma_n},
          {{.flag = "--strain-sigma",
            .python = "strain_sigma",
            .help = "free-strain noise at scale 1",
            .unit = "-",
            .range = NumericRange{0.0, 1e300}},
           &O::strain_sigma},
          {{.flag = "--replicates",
            .python = "replicates",
            .help = "synthetic data sets per cell",
            .range = NumericRange{1, 1000}},
           &O::replicates},
          {{.flag = "--seed", .python = "seed", .help = "seed of the data and the draws"}, &O::seed},
          {{.flag = "--draws", .python = "draws", .help = "draws of each fit for the static risk"}, &O::draws},
          {{.flag = "--draw-distribution",
            .python = "draw_distribution",
            .help = "distribution of the fit's coefficients (X24): t (n - p degrees of freedom: sigma is estimated) "
                    "or normal (X11)",
            .choices = {"t", "normal"}},
           &O::draw_distribution},
          {{.flag = "--c-sf-from",
            .python = "c_SF_from",
            .help = "c_SF grid start",
            .unit = "-",
            .range = ranges::kModelScale},
           &O::c_SF_from},
          {{.flag = "--c-sf-to",
            .python = "c_SF_to",
            .help = "c_SF grid end",
            .unit = "-",
            .range = ranges::kModelScale},
           &O::c_SF_to},
          {{.flag = "--c-sf-count", .python = "c_SF_count", .help = "c_SF grid values"}, &O::c_SF_count},
          {{.flag = "--alpha",
            .python = "alpha",
            .help = "target upper bound of the jump-up (chatter) probability",
            .unit = "-"},
           &O::alpha},
          {{.flag = "--arm", .python = "arm", .help = "arm file of the reference lift (P_sys, N)", .path = true},
           &O::arm_file},
          {{.flag = "--lift-deg",
            .python = "lift_deg",
            .help = "reference lift 0 -> this angle: its crossed transitions",
            .unit = "deg"},
           &O::lift_deg},
          {{.flag = "--force-order",
            .python = "force_order",
            .help = "polynomial order of the blocked-force fit",
            .range = NumericRange{1, 7}},
           &O::force_order},
          {{.flag = "--strain-order",
            .python = "strain_order",
            .help = "polynomial order of the free-strain fit",
            .range = NumericRange{1, 7}},
           &O::strain_order},
          {{.flag = "--study",
            .python = "study",
            .help = "robust-csf study: also the closed-loop robust c_SF per cell",
            .path = true},
           &O::study_file},
          {{.flag = "--closed-loop-draws", .python = "closed_loop_draws", .help = "draws per cell for the closed loop"},
           &O::closed_loop_draws},
          ThreadsRow(&O::threads, "threads"),
      }};
  return command;
}

CommandEntry PlanCharacterizationEntry() {
  return MakeEntry<PlanCharacterizationCommandOptions>(
      PlanCharacterizationCommand(), [](const PlanCharacterizationCommandOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunPlanCharacterization(o, f); });
      });
}

}  // namespace famvr::commands
