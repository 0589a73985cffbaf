// famvr force-strain: the force-strain space of Figures 8 and 9 (docs/model.md section 9):
// per strain, the output-force interval of each recruitment state and the gaps,
// overlaps and dwells between consecutive states.

#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "core/controller_model.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/study_output.h"
#include "studies/io/actuator_file.h"
#include "studies/io/provenance.h"
#include "studies/maps/force_strain.h"

namespace famvr::commands {

namespace {
/// Strain points of force-strain at most (about 12 s and 0.7 GB).
constexpr int kMaxForceStrainPoints = 10000;
}  // namespace

nlohmann::json RunForceStrain(const ForceStrainCliOptions& cli, OutputFolder& folder) {
  ForceStrainCliOptions o = cli;
  const auto [data, p_sys, bundle] =
      LoadMapInputs(o.actuator_file, o.bundle_file, o.psys_kPa, std::numeric_limits<double>::quiet_NaN(), 2, &o.units);
  if (*o.units < 2)
    throw InputError("--units " + std::to_string(*o.units) + ": a bundle needs 2 or more MUs to recruit");
  if (o.strain_points > kMaxForceStrainPoints) {
    // Measured (issue 13): 100,000 points took 117 s and 6.6 GB, i.e. about 1.2 ms and 66 kB per point.
    std::ostringstream m;
    m << "--strain-points " << o.strain_points << ": would take about " << o.strain_points * 1.2e-3 << " s and "
      << o.strain_points * 66e3 / 1e9 << " GB (about 1.2 ms and 66 kB per strain point); at most "
      << kMaxForceStrainPoints;
    throw InputError(m.str());
  }
  ForceStrainOptions options;
  options.units = *o.units;
  options.bundle = bundle;
  if (bundle.listed()) o.actuator_file = o.bundle_file;  // the CSV column names the MUs' file
  options.supply_pressure_pa = p_sys;
  options.c_SF = o.c_SF;
  options.model_resistance = o.resistance != "ignored";
  options.strain_points = o.strain_points;
  const std::vector<ForceStrainCurve> curves = ComputeForceStrainSpace(data.actuator, options);

  const std::string prefix = CsvNumber(p_sys) + "," + std::to_string(*o.units) + "," + CsvNumber(o.c_SF) + "," +
                             CsvText(o.actuator_file) + ",";
  std::ostringstream states_csv;
  states_csv << "psys_Pa,units,c_SF,actuator_file,scheme,scenario,strain,state,produced,lowest_force_N,"
                "highest_force_N\n";
  std::ostringstream boundaries_csv;
  boundaries_csv << "psys_Pa,units,c_SF,actuator_file,scheme,scenario,strain,from,to,gap_N,overlap_N,dwell_width_N\n";
  nlohmann::json json_curves = nlohmann::json::array();
  for (const ForceStrainCurve& c : curves) {
    const std::string key = std::string(SchemeName(c.scheme)) + "," + std::string(ScenarioKey(c.scenario)) + ",";
    nlohmann::json points = nlohmann::json::array();
    for (const ForceStrainPoint& p : c.points) {
      nlohmann::json states = nlohmann::json::array();
      for (const StateForceInterval& s : p.states) {
        states_csv << prefix << key << CsvNumber(p.strain) << "," << s.state << "," << (s.produced ? 1 : 0) << ",";
        if (s.produced) {
          states_csv << CsvNumber(s.lowest_force_n) << "," << CsvNumber(s.highest_force_n) << "\n";
          states.push_back({{"state", s.state},
                            {"produced", true},
                            {"lowest_force_N", s.lowest_force_n},
                            {"highest_force_N", s.highest_force_n}});
        } else {
          states_csv << ",\n";
          states.push_back({{"state", s.state}, {"produced", false}});
        }
      }
      nlohmann::json boundaries = nlohmann::json::array();
      for (const StateBoundary& b : p.boundaries) {
        boundaries_csv << prefix << key << CsvNumber(p.strain) << "," << b.from_state << "," << b.to_state << ","
                       << CsvNumber(b.gap_n) << "," << CsvNumber(b.overlap_n) << "," << CsvNumber(b.dwell_width_n)
                       << "\n";
        boundaries.push_back({{"from", b.from_state},
                              {"to", b.to_state},
                              {"gap_N", b.gap_n},
                              {"overlap_N", b.overlap_n},
                              {"dwell_width_N", b.dwell_width_n}});
      }
      points.push_back({{"strain", p.strain}, {"states", states}, {"boundaries", boundaries}});
    }
    json_curves.push_back({{"scheme", std::string(SchemeName(c.scheme))},
                           {"scenario", std::string(ScenarioKey(c.scenario))},
                           {"max_gap_N", c.max_gap_n},
                           {"max_overlap_N", c.max_overlap_n},
                           {"max_dwell_width_N", c.max_dwell_width_n},
                           {"state_free_strain", c.state_free_strain},
                           {"points", points}});
  }
  nlohmann::json scenarios = nlohmann::json::array();
  for (ModelScenario s : options.scenarios) scenarios.push_back(std::string(ScenarioKey(s)));
  nlohmann::json out = {{"inputs",
                         {{"psys_Pa", p_sys},
                          {"units", *o.units},
                          {"c_SF", o.c_SF},
                          {"strain_points", o.strain_points},
                          {"strain_max", data.actuator.FreeStrain(p_sys)},
                          {"scenarios", scenarios},
                          {"actuator", ActuatorInputJson(o.actuator_file, data)}}},
                        {"curves", json_curves}};
  if (bundle.listed() || !o.bundle_file.empty()) out["inputs"]["bundle"] = MapBundleJson(o.bundle_file);
  if (data.actuator.resistive()) out["inputs"]["resistance"] = o.resistance;  // section 17
  out["provenance"] =
      Provenance(out["inputs"], {{"--actuator", ProvenanceJsonFile(o.actuator_file, ActuatorToJson(data))}});
  nlohmann::json printed = {{"states_csv", folder.Write("force_strain_states.csv", states_csv.str())},
                            {"boundaries_csv", folder.Write("force_strain_boundaries.csv", boundaries_csv.str())},
                            {"json", folder.WriteJson("force_strain.json", out)}};
  nlohmann::json summary = nlohmann::json::array();
  for (const nlohmann::json& c : json_curves) {
    summary.push_back({{"scheme", c["scheme"]},
                       {"scenario", c["scenario"]},
                       {"max_gap_N", c["max_gap_N"]},
                       {"max_overlap_N", c["max_overlap_N"]},
                       {"max_dwell_width_N", c["max_dwell_width_N"]},
                       {"state_free_strain", c["state_free_strain"]}});
  }
  printed["curves"] = summary;
  return printed;
}

const Command<ForceStrainCliOptions>& ForceStrainCommand() {
  using O = ForceStrainCliOptions;
  static const Command<O> command = [] {
    Command<O> c{
        {.name = "force-strain",
         .python = "force_strain",
         .description =
             "Figures 8-9: on a strain grid from 0 to eps_fit(P_sys), the output-force interval of each recruitment\n"
             "state and the gaps, overlaps and dwells between consecutive states, for batch and orderly bundles and\n"
             "the corrected, uncorrected, over_both and under_both controller models (docs/model.md section 9)."},
        BundleMapRows<O>(&O::bundle_file, &O::actuator_file, nullptr, &O::psys_kPa, &O::units, 2, &O::c_SF)};
    c.options.push_back({{.flag = "--strain-points",
                          .python = "strain_points",
                          .help = "strains from 0 to eps_fit(P_sys), both included",
                          .range = NumericRange{2, 1000000000}},
                         &O::strain_points});
    c.options.push_back(ResistanceRow<O>(&O::resistance));
    c.options.push_back(OutRow(&O::out_dir, "output folder"));
    return c;
  }();
  return command;
}

CommandEntry ForceStrainEntry() {
  return MakeEntry<ForceStrainCliOptions>(
      ForceStrainCommand(), [](const ForceStrainCliOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunForceStrain(o, f); });
      });
}

}  // namespace famvr::commands
