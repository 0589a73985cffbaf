// famvr anti-chatter: the comparison of the anti-chatter rules (issue 18; docs/model.md
// sections 7, 10, 12): design values of c_SF, hysteresis h, minimum dwell t_d and
// combinations per s_eps and scheme (tune-csf's bisection), and the evaluation set's
// metrics at those values. DIR/design_curves.csv, DIR/anti_chatter.csv, DIR/anti_chatter.json.

#include <cmath>
#include <iostream>
#include <memory>

#include "base/csv.h"
#include "core/units.h"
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
#include "studies/tuning/anti_chatter.h"

namespace famvr::commands {

nlohmann::json RunAntiChatterCommand(const AntiChatterCommandOptions& c, OutputFolder& folder) {
  const bool root = MpiSession::is_root();
  const nlohmann::json study =
      c.resolved_study ? *c.resolved_study : ResolveStudyReferences(ReadJsonFile(c.study_file), c.study_file);
  AntiChatterOptions options = ParseAntiChatterStudy(study, c.study_file);
  options.threads = c.threads > 0 ? c.threads : DefaultSweepThreads();
  options.progress = root;
  if (root && !folder.in_memory()) EnsureDirectory(c.out_dir);
  RootLog() << "famvr: anti-chatter: " << options.s_eps.size() << " s_eps x " << options.schemes.size() << " schemes x "
            << options.rules.size() << " rules on " << options.threads << " threads\n";
  const AntiChatterSummary summary = RunAntiChatter(options);

  std::string curves_csv =
      "scheme,rule,variable,s_eps,required_value,chatter_free_in_range,largest_chattering,"
      "design_mean_IAE_rad_s,design_mean_efficiency,evaluations\n";
  nlohmann::ordered_json curves = nlohmann::ordered_json::array();
  for (size_t k = 0; k < summary.curves.size(); ++k) {
    const std::string& key = summary.curve_keys[k];
    const std::string scheme = key.substr(0, key.find('/')), rule = key.substr(key.find('/') + 1);
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (const CsfPoint& p : summary.curves[k].points) {
      const bool found = p.chatter_free_in_range;
      // Every row through the one CSV writer (base/csv.h): rule names and labels are the user's text.
      AppendCsvRow(curves_csv, {scheme, rule, summary.curves[k].variable, FiniteNumberText(p.s_eps),
                                FiniteNumberText(found ? p.required_c_SF : NAN), found ? "1" : "0",
                                FiniteNumberText(p.chattering_below), FiniteNumberText(p.at_required.mean_IAE_rad_s),
                                FiniteNumberText(p.at_required.mean_efficiency), std::to_string(p.evaluations)});
      points.push_back({{"s_eps", p.s_eps},
                        {"required_value", found ? NumberOrNull(p.required_c_SF) : nullptr},
                        {"chatter_free_in_range", found},
                        {"largest_chattering_value", NumberOrNull(p.chattering_below)}});
    }
    curves.push_back(
        {{"scheme", scheme}, {"rule", rule}, {"variable", summary.curves[k].variable}, {"points", points}});
  }
  std::string rows_csv =
      "s_eps,scheme,rule,variable,value,chatter_free_in_range,trajectory,chatter,switches_plus,reversals_plus,"
      "reversals_minus,IAE_rad_s,efficiency,E_in_J,max_abs_error_deg,final_theta_deg\n";
  for (const AntiChatterRow& r : summary.rows) {
    const SimulationResult& x = r.result;
    AppendCsvRow(rows_csv,
                 {FiniteNumberText(r.s_eps), r.scheme, r.rule, r.variable, FiniteNumberText(r.value),
                  r.chatter_free_in_range ? "1" : "0", r.label, x.chatter ? "1" : "0", std::to_string(x.switches_plus),
                  std::to_string(x.reversals_plus), std::to_string(x.reversals_minus), FiniteNumberText(x.IAE_rad_s),
                  FiniteNumberText(x.efficiency), FiniteNumberText(x.E_in_J), FiniteNumberText(x.max_abs_error_deg),
                  FiniteNumberText(x.final_state.theta_rad * kRadToDeg)});
  }
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (const AntiChatterRule& r : options.rules) {
    nlohmann::ordered_json fixed = nlohmann::ordered_json::object();
    for (size_t i = 0; i < r.fixed_fields.size(); ++i) fixed[r.fixed_fields[i]] = r.fixed_values[i];
    rules.push_back({{"name", r.name},
                     {"variable", r.variable},
                     {"lower", r.lower},
                     {"upper", r.upper},
                     {"tolerance", r.tolerance},
                     {"fixed", fixed}});
  }
  nlohmann::ordered_json out = {{"study", c.study_file},
                                {"s_eps", options.s_eps},
                                {"schemes", options.schemes},
                                {"rules", rules},
                                {"design_set", options.design_set},
                                {"evaluation_set", options.evaluation_set},
                                {"evaluation_labels", options.evaluation_labels},
                                {"design_curves", curves},
                                {"simulations", summary.simulations},
                                {"threads", options.threads},
                                {"wall_s", summary.wall_s}};
  out["provenance"] = Provenance({{"study", study}}, {{"--study", ProvenanceJsonFile(c.study_file, study)}});
  if (root) {
    folder.Write("design_curves.csv", curves_csv);
    folder.Write("anti_chatter.csv", rows_csv);
    folder.Write("anti_chatter.json", out.dump(2) + "\n");
  }
  RootLog() << "famvr: anti-chatter: " << summary.simulations << " simulations in " << summary.wall_s << " s; wrote "
            << c.out_dir << "/design_curves.csv, anti_chatter.csv, anti_chatter.json\n";
  return {{"design_curves_csv", c.out_dir + "/design_curves.csv"},
          {"csv", c.out_dir + "/anti_chatter.csv"},
          {"json", c.out_dir + "/anti_chatter.json"},
          {"simulations", summary.simulations},
          {"wall_s", summary.wall_s}};
}

const Command<AntiChatterCommandOptions>& AntiChatterCommand() {
  using O = AntiChatterCommandOptions;
  static const Command<O> command{
      {.name = "anti-chatter",
       .python = "anti_chatter",
       .description =
           "Compare the anti-chatter rules (docs/model.md sections 7, 12: c_SF, hysteresis h, minimum dwell t_d and\n"
           "combinations): per s_eps and scheme the smallest chatter-free value of each rule on the design set\n"
           "(tune-csf's bisection), then the evaluation set's chatter, reversals, IAE, efficiency and max error "
           "there.\n"
           "Writes DIR/design_curves.csv, DIR/anti_chatter.csv and DIR/anti_chatter.json."},
      {
          StudyRow<O>(&O::study_file, &O::resolved_study, true,
                      "study file (JSON with an \"anti_chatter\" object, e.g. studies-data/anti_chatter.json)"),
          OutRow<O>(&O::out_dir, "output folder (created)"),
          ThreadsRow<O>(&O::threads),
      }};
  return command;
}

CommandEntry AntiChatterEntry() {
  return MakeEntry<AntiChatterCommandOptions>(
      AntiChatterCommand(), [](const AntiChatterCommandOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunAntiChatterCommand(o, f); });
      });
}

}  // namespace famvr::commands
