// famvr transition-risk: the static transition risk of a fit's uncertainty (docs/model.md
// section 15, X19; studies/uncertainty/transition_risk.h): for draws of the plant's fit (X11)
// and the nominal controller x c_SF, the probabilities of jump up, jump down, dwell and none
// per scheme, transition and strain. No simulation.

#include <chrono>
#include <iostream>
#include <memory>

#include "studies/commands/command_list.h"
#include "studies/commands/uncertainty_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"
#include "studies/io/numeric_field.h"
#include "studies/io/provenance.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sampling/wilson_interval.h"
#include "studies/uncertainty/transition_risk.h"

namespace famvr::commands {

nlohmann::json RunTransitionRisk(const TransitionRiskCommandOptions& o, OutputFolder& folder) {
  const auto started = std::chrono::steady_clock::now();
  if (o.draws <= 0) throw InputError("--draws must be >= 1, got " + std::to_string(o.draws));
  RefuseUnaffordableDraws("--draws", o.draws);
  if (o.c_SF.empty()) throw InputError("--c-sf: the c_SF list is empty");
  for (double c : o.c_SF) {
    if (!ranges::kModelScale.Contains(c))
      throw InputError("--c-sf: c_SF must be " + ranges::kModelScale.Text() + ", got " + FormatNumber(c));
  }
  if (o.min_jump_N && !(*o.min_jump_N > 0.0 && std::isfinite(*o.min_jump_N)))
    throw InputError("--min-jump-N must be > 0, got " + FormatNumber(*o.min_jump_N));
  if (o.units < 2 || o.units > kMaxUnitsPerBundle) {
    throw InputError("--units must be 2 .. " + std::to_string(kMaxUnitsPerBundle) + " (transitions need 2 MUs)");
  }
  const ActuatorData base = LoadActuatorFile(o.actuator_file);
  const FitDistribution fit = FitDistribution::Load(o.fit_file, base);
  const double p_sys = o.psys_kPa * 1e3;
  ValidateSupplyPressure(fit.nominal(), p_sys, "--psys-kPa");

  TransitionRiskOptions options;
  options.c_SF = o.c_SF;
  options.units = o.units;
  options.supply_pressure_pa = p_sys;
  options.threads = o.threads;
  if (o.min_jump_N) options.min_jump_n = *o.min_jump_N;
  const double eps_top = fit.nominal().actuator.FreeStrain(p_sys);
  if (o.strain) {
    if (!(*o.strain >= 0.0 && *o.strain < 1.0))
      throw InputError("--strain must be in [0, 1), got " + FormatNumber(*o.strain));
    // Beyond eps_fit(P_sys) of the nominal fit the model's F_max is 0: no transition, a "no risk" that says nothing.
    if (!(*o.strain <= eps_top)) {
      throw InputError("--strain " + FormatNumber(*o.strain) +
                       " is beyond the nominal fit's free strain eps_fit(P_sys) = " + FormatNumber(eps_top) +
                       " at --psys-kPa " + FormatNumber(o.psys_kPa) +
                       " (no MU produces force there: no transition to classify); at most " + FormatNumber(eps_top));
    }
    options.strains = {*o.strain};
  } else {
    if (o.strain_points < 1) throw InputError("--strain-points must be >= 1");
    // 0 .. eps_fit(P_sys) of the nominal fit, both ends included (one point: 0).
    for (int i = 0; i < o.strain_points; ++i) {
      options.strains.push_back(o.strain_points == 1 ? 0.0 : eps_top * i / (o.strain_points - 1));
    }
  }
  FitDrawStats stats;
  const std::vector<Actuator> draws = fit.DrawMany(o.seed, o.draws, o.threads, &stats);
  const std::string warning = stats.Warning(o.fit_file);
  if (!warning.empty()) std::cerr << "famvr: transition-risk: " << warning << "\n";
  const std::vector<TransitionRiskRow> rows = ComputeTransitionRisk(fit.nominal().actuator, draws, options);
  const FitDrawShift shift = DrawShift(fit.nominal().actuator, draws, p_sys);

  std::string csv =
      "scheme,from,to,strain,c_SF,draws,p_jump_up,p_jump_down,p_dwell,p_none,p_jump_up_low,p_jump_up_high,"
      "jump_median_N,jump_p95_N,min_jump_N,p_jump_up_above,p_jump_up_above_low,p_jump_up_above_high\n";
  nlohmann::ordered_json worst = nlohmann::ordered_json::array();
  for (const TransitionRiskRow& r : rows) {
    const double n = static_cast<double>(r.draws);
    const ProportionInterval up = WilsonInterval(r.jump_up, r.draws);
    const ProportionInterval above = WilsonInterval(r.jump_up_above, r.draws);
    csv += std::string(SchemeName(r.scheme)) + "," + std::to_string(r.from_state) + "," +
           std::to_string(r.from_state + 1) + "," + FormatNumber(r.strain) + "," + FormatNumber(r.c_SF) + "," +
           std::to_string(r.draws) + "," + FormatNumber(r.jump_up / n) + "," + FormatNumber(r.jump_down / n) + "," +
           FormatNumber(r.dwell / n) + "," + FormatNumber(r.none / n) + "," + FormatNumber(up.low) + "," +
           FormatNumber(up.high) + "," + FormatNumber(r.jump_median_n) + "," + FormatNumber(r.jump_p95_n) + "," +
           FormatNumber(r.min_jump_n) + "," + FormatNumber(above.p) + "," + FormatNumber(above.low) + "," +
           FormatNumber(above.high) + "\n";
  }
  // Per c_SF and scheme: the largest jump-up probability over transitions and strains.
  for (double c : o.c_SF) {
    for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
      const TransitionRiskRow* best = nullptr;
      const TransitionRiskRow* best_above = nullptr;  // the largest P(jump up > threshold)
      for (const TransitionRiskRow& r : rows) {
        if (r.c_SF != c || r.scheme != scheme) continue;
        if (best == nullptr || r.jump_up > best->jump_up) best = &r;
        if (best_above == nullptr || r.jump_up_above > best_above->jump_up_above) best_above = &r;
      }
      if (best == nullptr) continue;
      const ProportionInterval up = WilsonInterval(best->jump_up, best->draws);
      const ProportionInterval above = WilsonInterval(best_above->jump_up_above, best_above->draws);
      worst.push_back({{"c_SF", c},
                       {"scheme", SchemeName(scheme)},
                       {"max_p_jump_up", up.p},
                       {"p_jump_up_high", up.high},
                       {"from", best->from_state},
                       {"to", best->from_state + 1},
                       {"strain", best->strain},
                       {"jump_median_N", best->jump_median_n},
                       {"jump_p95_N", best->jump_p95_n},
                       {"max_p_jump_up_above", above.p},
                       {"p_jump_up_above_high", above.high},
                       {"above_from", best_above->from_state},
                       {"above_to", best_above->from_state + 1},
                       {"above_strain", best_above->strain},
                       {"above_min_jump_N", best_above->min_jump_n},
                       {"above_jump_p95_N", best_above->jump_p95_n}});
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  nlohmann::ordered_json out = {
      {"definition",
       "X19: for each draw of the plant's fit (X11) and the nominal controller x c_SF, each transition k -> k+1 "
       "classified by docs/model.md section 9 from exact one-sided limits; p_* are fractions of the draws; "
       "p_jump_up_low/high the Wilson 95 % interval (X17); a batch transition that is both a jump down and a dwell "
       "counts as a jump down; jump_median_N and jump_p95_N: the median and 95th percentile of the signed jump "
       "T_after - T_before over the draws (linear interpolation); p_jump_up_above: the fraction of draws with a jump "
       "up larger than min_jump_N (--min-jump-N, default 1 % of the state's F_max: k M(P_sys, eps) of the "
       "controller's model, the control signal at the transition)"},
      {"inputs",
       {{"fit", o.fit_file},
        {"actuator", o.actuator_file},
        {"draws", o.draws},
        {"seed", o.seed},
        {"c_SF", o.c_SF},
        {"strains", options.strains},
        {"units", o.units},
        {"psys_Pa", p_sys},
        {"min_jump_N", o.min_jump_N ? nlohmann::ordered_json(*o.min_jump_N) : nlohmann::ordered_json(nullptr)},
        {"relative_tolerance", options.relative_tolerance}}},
      {"fit_dimension", fit.dimension()},
      {"draws_accepted", stats.accepted},
      {"draws_rejected", stats.rejected},
      {"rejection_rate", stats.rejection_rate()},
      {"rejection_shift", shift.ToJson()},
      {"max_jump_up", worst},
      {"rows", rows.size()},
      {"wall_s", wall_s}};
  out["provenance"] = Provenance(nlohmann::json(out["inputs"]), {{"--fit", ProvenanceTextFile(o.fit_file)}});
  if (!folder.in_memory()) EnsureDirectory(o.out_dir);
  folder.Write("transition_risk.csv", csv);
  folder.Write("transition_risk.json", out.dump(2) + "\n");
  std::cerr << "famvr: transition-risk: " << o.draws << " draws (" << stats.rejected << " rejected) x "
            << options.strains.size() << " strains x " << o.c_SF.size() << " c_SF in " << wall_s << " s; wrote "
            << o.out_dir << "/transition_risk.csv and .json\n";
  return {{"csv", o.out_dir + "/transition_risk.csv"},
          {"json", o.out_dir + "/transition_risk.json"},
          {"rows", rows.size()},
          {"max_jump_up", worst},
          {"wall_s", wall_s}};
}

const Command<TransitionRiskCommandOptions>& TransitionRiskCommand() {
  using O = TransitionRiskCommandOptions;
  static const Command<O> command{
      {.name = "transition-risk",
       .python = "transition_risk",
       .description =
           "Static transition risk of a fit's uncertainty (docs/model.md, X19): plants drawn from FIT.json's\n"
           "covariance (X11), the controller on the nominal fit x c_SF; per scheme, transition k -> k+1 and strain\n"
           "the probabilities of jump up (chatter risk), jump down, dwell and none, the jump's median and 95th\n"
           "percentile [N] and P(jump up > --min-jump-N). No simulation. Writes\n"
           "DIR/transition_risk.csv and DIR/transition_risk.json."},
      {
          {{.flag = "--fit",
            .python = "fit",
            .help = "fit file with covariance (famvr fit's output)",
            .required = true,
            .path = true},
           &O::fit_file},
          OutRow(&O::out_dir, "output folder (created)"),
          ActuatorRow(&O::actuator_file, "geometry and pressure range when the fit file has none"),
          {{.flag = "--draws", .python = "draws", .help = "draws of the fit"}, &O::draws},
          {{.flag = "--seed", .python = "seed", .help = "seed of the draws"}, &O::seed},
          {{.flag = "--c-sf",
            .python = "c_SF",
            .help = "c_SF values (comma-separated)",
            .unit = "-",
            .range = ranges::kModelScale},
           &O::c_SF},
          {{.flag = "--strain",
            .python = "strain",
            .help = "one strain (instead of a grid)",
            .unit = "-",
            .range = NumericRange{0.0, 1e300}},
           &O::strain},
          {{.flag = "--strain-points",
            .python = "strain_points",
            .help = "strains from 0 to eps_fit(P_sys) of the nominal fit",
            .range = NumericRange{1, 100000},
            .excludes = {"--strain"}},
           &O::strain_points},
          {{.flag = "--units", .python = "units", .help = "MUs per bundle"}, &O::units},
          {{.flag = "--min-jump-N",
            .python = "min_jump_N",
            .help = "jump threshold of p_jump_up_above (X19); default 1 % of the state's F_max, k M(P_sys, eps) "
                    "of the controller's model",
            .unit = "N",
            .range = NumericRange{0.0, 1e300, true}},
           &O::min_jump_N},
          SupplyPressureRow(&O::psys_kPa, NumericRange{0.0, 1e300, true}),
          ThreadsRow(&O::threads, "threads"),
      }};
  return command;
}

CommandEntry TransitionRiskEntry() {
  return MakeEntry<TransitionRiskCommandOptions>(
      TransitionRiskCommand(), [](const TransitionRiskCommandOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunTransitionRisk(o, f); });
      });
}

}  // namespace famvr::commands
