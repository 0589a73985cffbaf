// famvr reproduce's parts for issue 15: the robust c_SF of the fit of
// data/latex_characterization.csv (studies-data/robust_csf.json), its static transition risk,
// and the plan "safe c_SF vs the number of lab points".

#include "studies/commands/uncertainty_runs.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"

namespace famvr::commands {

std::vector<UncertaintyPart> MakeUncertaintyParts(const std::string& fit_file, const std::string& study, bool quick,
                                                  int threads) {
  std::vector<UncertaintyPart> parts;
  parts.push_back(
      {"robust_csf",
       "robust c_SF over plants drawn from the fit's covariance (X11, X17, X18), with its cost in IAE and efficiency",
       {{"study", study},
        {"fit", fit_file},
        {"quick", quick ? "10 draws, 1 s lifts, c_SF 1 .. 1.27 in 4" : "as in the study"}},
       [=](const std::string& dir) {
         RobustCsfCommandOptions c;
         c.study_file = study;
         c.fit_file = fit_file;
         c.out_dir = dir;
         c.threads = threads;
         c.resume = true;  // continues an interrupted run; starts fresh without a partial file
         if (quick) {
           nlohmann::json resolved = ResolveStudyReferences(ReadJsonFile(study), study);
           nlohmann::json& r = resolved.at("robust_csf");
           r["draws"] = 10;
           r["c_SF"] = {{"from", 1.0}, {"to", 1.27}, {"count", 4}};
           r["tolerance"] = 0.01;
           for (nlohmann::json& dim : r.at("trajectories").at("grid")) {
             if (dim.at("field") == "trajectory.duration_s") dim["values"] = {1.0};
           }
           c.resolved_study = resolved;
         }
         const nlohmann::json r = WriteInto(RunRobustCsf, c, c.out_dir);
         return UncertaintyPartOutput{
             {r.at("json"), r.at("csv"), r.at("by_trajectory_csv"), r.at("runs_csv"), r.at("runs_json")}, r};
       }});
  parts.push_back({"transition_risk",
                   "static transition risk of the fit's uncertainty (X19) over strain for c_SF 1, 1.02, 1.05, 1.1",
                   {{"fit", fit_file}, {"draws", quick ? 200 : 5000}, {"strain_points", quick ? 10 : 50}},
                   [=](const std::string& dir) {
                     TransitionRiskCommandOptions t;
                     t.fit_file = fit_file;
                     t.out_dir = dir;
                     t.draws = quick ? 200 : 5000;
                     t.strain_points = quick ? 10 : 50;
                     t.c_SF = {1.0, 1.02, 1.05, 1.1};
                     t.seed = 20240611;
                     t.threads = threads;
                     const nlohmann::json r = WriteInto(RunTransitionRisk, t, t.out_dir);
                     return UncertaintyPartOutput{{r.at("csv"), r.at("json")}, r};
                   }});
  parts.push_back(
      {"plan",
       "planning the lab work: static safe c_SF vs the number of characterization points and the noise",
       {{"points", quick ? "6, 14" : "6, 8, 10, 14, 20, 28, 42, 56"},
        {"noise_scales", quick ? "1" : "0.5, 1, 2"},
        {"replicates", quick ? 1 : 3}},
       [=](const std::string& dir) {
         PlanCharacterizationCommandOptions p;
         p.out_dir = dir;
         p.points = quick ? std::vector<int>{6, 14} : std::vector<int>{6, 8, 10, 14, 20, 28, 42, 56};
         p.noise_scales = quick ? std::vector<double>{1.0} : std::vector<double>{0.5, 1.0, 2.0};
         p.replicates = quick ? 1 : 3;
         p.draws = quick ? 200 : 1000;
         p.seed = 20240611;
         p.threads = threads;
         const nlohmann::json r = WriteInto(RunPlanCharacterization, p, p.out_dir);
         return UncertaintyPartOutput{{r.at("csv"), r.at("risk_csv"), r.at("calibration_csv"), r.at("json")}, r};
       }});
  return parts;
}

}  // namespace famvr::commands
