// famvr tune-csf: the smallest chatter-free c_SF for each controller
// free-strain error s_eps (studies/tuning/csf_curve.h); DIR/csf_curve.csv and .json.

#include <cmath>
#include <iostream>
#include <memory>

#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/json_number.h"
#include "studies/io/provenance.h"
#include "studies/io/study_file.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/tuning/csf_curve.h"

namespace famvr::commands {

nlohmann::json RunTuneCsf(const TuneCsfCommandOptions& c, OutputFolder& folder) {
  // Under MPI every rank runs the same optimization in lockstep (SimulateAll
  // across ranks); rank 0 alone reports and writes (issue 9).
  const bool root = MpiSession::is_root();
  std::ostream& log = RootLog();
  const nlohmann::json study =
      c.resolved_study ? *c.resolved_study : ResolveStudyReferences(ReadJsonFile(c.study_file), c.study_file);
  CsfCurveOptions options = ParseCsfStudy(study, c.study_file);
  options.threads = c.threads > 0 ? c.threads : DefaultSweepThreads();
  options.progress_terminal = ProgressReporter::StderrIsTerminal();
  options.progress = root;
  if (root && !folder.in_memory()) EnsureDirectory(c.out_dir);
  const std::string& var = options.variable;  // c_SF, or a switching rule (docs/model.md section 12)
  log << "famvr: tune-csf: " << options.s_eps.size() << " s_eps values, " << var << " in [" << options.c_SF_lower
      << ", " << options.c_SF_upper << "] to " << options.tolerance << ", " << options.set.size() << " trajectories on "
      << options.threads << " threads\n";
  const CsfCurveSummary curve = ComputeCsfCurve(options);

  std::string csv = "s_eps,required_" + var +
                    ",chatter_free_in_range,mean_efficiency,mean_IAE_rad_s,mean_E_in_J,"
                    "chattering_trajectories,evaluations\n";
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const CsfPoint& p : curve.points) {
    // Without a chatter-free c_SF in range the metrics are those at c_SF_upper, reported apart.
    const bool found = p.chatter_free_in_range;
    csv += FiniteNumberText(p.s_eps) + "," + FiniteNumberText(p.required_c_SF) + "," + (found ? "1" : "0") + "," +
           FiniteNumberText(found ? p.at_required.mean_efficiency : NAN) + "," +
           FiniteNumberText(found ? p.at_required.mean_IAE_rad_s : NAN) + "," +
           FiniteNumberText(found ? p.at_required.mean_E_in_J : NAN) + "," +
           std::to_string(p.at_required.chatter_count) + "," + std::to_string(p.evaluations) + "\n";
    nlohmann::ordered_json row = {{"s_eps", p.s_eps},
                                  {"required_" + var, NumberOrNull(p.required_c_SF)},
                                  {"chatter_free_in_range", found},
                                  {"mean_efficiency", found ? NumberOrNull(p.at_required.mean_efficiency) : nullptr},
                                  {"mean_IAE_rad_s", found ? NumberOrNull(p.at_required.mean_IAE_rad_s) : nullptr},
                                  {"mean_E_in_J", found ? NumberOrNull(p.at_required.mean_E_in_J) : nullptr},
                                  {"largest_chattering_" + var, NumberOrNull(p.chattering_below)},
                                  {"evaluations", p.evaluations}};
    if (!found) {
      row["at_" + var + "_upper"] = {{"chattering_trajectories", p.at_required.chatter_count},
                                     {"mean_efficiency", NumberOrNull(p.at_required.mean_efficiency)},
                                     {"mean_IAE_rad_s", NumberOrNull(p.at_required.mean_IAE_rad_s)}};
    }
    rows.push_back(row);
  }
  const nlohmann::ordered_json out = {
      {"study", c.study_file},
      {"provenance", Provenance({{"study", study}}, {{"--study", ProvenanceJsonFile(c.study_file, study)}})},
      {"variable", var},
      {"field", options.field},
      {"method", "bisection on " + var + " assuming chatter is monotone in " + var +
                     " over the range (chatter-free at c implies chatter-free above c); required_" + var +
                     " is a verified chatter-free value within tolerance of the threshold"},
      {var + "_lower", options.c_SF_lower},
      {var + "_upper", options.c_SF_upper},
      {"tolerance", options.tolerance},
      {"trajectories", options.set.size()},
      {"curve", rows},
      {"rounds", curve.rounds},
      {"simulations", curve.simulations},
      {"threads", options.threads},
      {"wall_s", curve.wall_s}};
  if (root) folder.Write("csf_curve.csv", csv);
  if (root) folder.Write("csf_curve.json", out.dump(2) + "\n");
  log << "famvr: " << curve.BriefReport() << "\n";
  for (const CsfPoint& p : curve.points) {
    if (!p.chatter_free_in_range) {
      log << "famvr: tune-csf: s_eps = " << p.s_eps << ": " << p.at_required.chatter_count << " of "
          << p.at_required.trajectories << " trajectories still chatter at " << var << " = " << options.c_SF_upper
          << " (required_" << var << " null)\n";
    }
  }
  log << "famvr: tune-csf: wrote " << c.out_dir << "/csf_curve.csv and " << c.out_dir << "/csf_curve.json\n";
  return {{"csv", c.out_dir + "/csf_curve.csv"},
          {"json", c.out_dir + "/csf_curve.json"},
          {"points", curve.points.size()},
          {"simulations", curve.simulations},
          {"wall_s", curve.wall_s}};
}

const Command<TuneCsfCommandOptions>& TuneCsfCommand() {
  using O = TuneCsfCommandOptions;
  static const Command<O> command{
      {.name = "tune-csf",
       .python = "tune_csf",
       .description =
           "For each controller free-strain scale s_eps of the study's list, the smallest c_SF in a range for which "
           "no\ntrajectory of the set chatters (bisection, assuming chatter is monotone in c_SF), with the set's mean\n"
           "efficiency and IAE there. With tune_csf.variable = hysteresis or min_dwell_s the same for the switching\n"
           "rules' h or t_d (docs/model.md, X1-X4). Writes DIR/csf_curve.csv and DIR/csf_curve.json."},
      {
          StudyRow<O>(&O::study_file, &O::resolved_study, true,
                      "study file (JSON with a \"tune_csf\" object; see README)"),
          OutRow<O>(&O::out_dir, "output folder (created)"),
          ThreadsRow<O>(&O::threads),
      }};
  return command;
}

CommandEntry TuneCsfEntry() {
  return MakeEntry<TuneCsfCommandOptions>(TuneCsfCommand(), [](const TuneCsfCommandOptions& o, const RunContext& c) {
    return RunInFolder(o.out_dir, c, false, [&](OutputFolder& f) { return RunTuneCsf(o, f); });
  });
}

}  // namespace famvr::commands
