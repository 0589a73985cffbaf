// famvr transition-map: Table 2 of the study, the classification of every recruitment
// transition (none / jump up / jump down / dwell) for {batch, orderly} x the eight
// controller-model scenarios (docs/model.md sections 7 and 9), from exact one-sided limits.

#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "core/controller_model.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/study_output.h"
#include "studies/commands/switching_options.h"
#include "studies/commands/transition_output.h"
#include "studies/io/actuator_file.h"
#include "studies/io/provenance.h"
#include "studies/maps/transition_map.h"

namespace famvr::commands {

nlohmann::json RunTransitionMap(const TransitionMapCliOptions& cli, OutputFolder& folder) {
  TransitionMapCliOptions o = cli;
  const auto [data, p_sys, bundle] = LoadMapInputs(o.actuator_file, o.bundle_file, o.psys_kPa, o.strain, 2, &o.units);
  if (*o.units < 2)
    throw InputError("--units " + std::to_string(*o.units) + ": a bundle needs 2 or more MUs to recruit");
  if (!(o.scale_max > o.scale_min)) throw InputError("--scale-max must exceed --scale-min");
  TransitionMapOptions options;
  options.strain = o.strain;
  options.units = *o.units;
  options.bundle = bundle;
  if (bundle.listed()) o.actuator_file = o.bundle_file;  // the CSV column names the MUs' file
  options.supply_pressure_pa = p_sys;
  options.c_SF = o.c_SF;
  options.model_resistance = o.resistance != "ignored";
  options.hysteresis = o.hysteresis;
  const bool branches = o.hysteresis > 0.0;  // rows of both branches (section 12); h = 0 keeps the layout
  const std::vector<TransitionMapRow> rows = ComputeTransitionMap(data.actuator, options);

  const nlohmann::json actuator = ActuatorInputJson(o.actuator_file, data);
  nlohmann::json json_rows = nlohmann::json::array();
  nlohmann::json printed_rows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "strain,psys_Pa,units,c_SF,actuator_file,scheme,scenario,discontinuity_type,direction,effect,onset_force_N";
  for (int k = 1; k < *o.units; ++k) {
    const std::string t = "_" + std::to_string(k) + "_to_" + std::to_string(k + 1);
    csv << ",control_signal" << t << "_N,force_before" << t << "_N,force_after" << t << "_N,jump" << t
        << "_N,dwell_width" << t << "_N";
  }
  // The falling branch's k+1 -> k shares the columns of k -> k+1 (the branch column says which).
  if (branches) csv << ",hysteresis,branch";
  csv << "\n";
  for (const TransitionMapRow& row : rows) {
    const TransitionAnalysis& a = row.analysis;
    nlohmann::json j = TransitionAnalysisJson(a);
    j["scheme"] = std::string(SchemeName(row.scheme));
    j["scenario"] = std::string(ScenarioKey(row.scenario));
    if (branches) {
      j["branch"] = std::string(MapBranchName(a.branch));
      j["hysteresis"] = o.hysteresis;
    }
    json_rows.push_back(j);
    printed_rows.push_back({{"scheme", j["scheme"]},
                            {"scenario", j["scenario"]},
                            {"discontinuity_type", j["discontinuity_type"]},
                            {"direction", j["direction"]},
                            {"effect", j["effect"]}});
    if (branches) printed_rows.back()["branch"] = j["branch"];
    csv << CsvNumber(o.strain) << "," << CsvNumber(p_sys) << "," << *o.units << "," << CsvNumber(o.c_SF) << ","
        << CsvText(o.actuator_file) << "," << SchemeName(row.scheme) << "," << ScenarioKey(row.scenario) << ","
        << DiscontinuityTypeName(a.type) << "," << JumpDirectionName(a.direction) << "," << CsvText(a.effect) << ","
        << CsvNumber(a.onset_force_n);
    for (int k = 1; k < *o.units; ++k) {
      if (static_cast<size_t>(k) <= a.transitions.size()) {
        // Falling transitions are listed k = N-1 .. 1: the one between k and k+1 is at N-1-k.
        const MapTransition& t =
            a.branch == MapBranch::kRising ? a.transitions[k - 1] : a.transitions[a.transitions.size() - k];
        csv << "," << CsvNumber(t.control_signal_n) << "," << CsvNumber(t.force_before_n) << ","
            << CsvNumber(t.force_after_n) << "," << CsvNumber(t.jump_n) << "," << CsvNumber(t.dwell_width_n);
      } else {
        csv << ",,,,,";  // no transition: the controller model sees no force at P_sys
      }
    }
    if (branches) csv << "," << CsvNumber(o.hysteresis) << "," << MapBranchName(a.branch);
    csv << "\n";
  }
  nlohmann::json out = {{"strain", o.strain},
                        {"psys_Pa", p_sys},
                        {"units", *o.units},
                        {"c_SF", o.c_SF},
                        {"relative_jump_tolerance", options.relative_tolerance},
                        {"actuator", actuator},
                        {"rows", json_rows}};
  if (branches) out["hysteresis"] = o.hysteresis;
  if (bundle.listed() || !o.bundle_file.empty()) out["bundle"] = MapBundleJson(o.bundle_file);
  if (data.actuator.resistive()) out["resistance"] = o.resistance;  // section 17
  out["provenance"] = Provenance(
      {{"strain", o.strain}, {"psys_Pa", p_sys}, {"units", *o.units}, {"c_SF", o.c_SF}, {"actuator", actuator}},
      {{"--actuator", ProvenanceJsonFile(o.actuator_file, ActuatorToJson(data))}});
  nlohmann::json printed = {{"json", folder.WriteJson("transition_map.json", out)},
                            {"csv", folder.Write("transition_map.csv", csv.str())}};

  if (o.model_error_grid) {
    std::cerr << "famvr: model-error grid " << o.grid_points << " x " << o.grid_points << " x 2 schemes\n";
    const std::vector<ModelErrorPoint> grid =
        ComputeModelErrorGrid(data.actuator, options, o.scale_min, o.scale_max, o.grid_points);
    std::ostringstream g;
    g << "strain,psys_Pa,units,c_SF,actuator_file,scheme,s_eps,s_F,discontinuity_type,direction,effect,"
         "max_jump_up_N,max_jump_down_N,max_dwell_width_N\n";
    int chatter_points = 0;
    for (const ModelErrorPoint& p : grid) {
      double up = 0.0, down = 0.0, dwell = 0.0;
      for (const MapTransition& t : p.analysis.transitions) {
        if (t.direction == JumpDirection::kIncrease) up = std::max(up, t.jump_n);
        if (t.direction == JumpDirection::kDecrease) down = std::max(down, -t.jump_n);
        dwell = std::max(dwell, t.dwell_width_n);
      }
      if (up > 0.0) ++chatter_points;
      g << CsvNumber(o.strain) << "," << CsvNumber(p_sys) << "," << *o.units << "," << CsvNumber(o.c_SF) << ","
        << CsvText(o.actuator_file) << "," << SchemeName(p.scheme) << "," << CsvNumber(p.s_eps) << ","
        << CsvNumber(p.s_F) << "," << DiscontinuityTypeName(p.analysis.type) << ","
        << JumpDirectionName(p.analysis.direction) << "," << CsvText(p.analysis.effect) << "," << CsvNumber(up) << ","
        << CsvNumber(down) << "," << CsvNumber(dwell) << "\n";
    }
    printed["model_error_csv"] = folder.Write("transition_map_model_error.csv", g.str());
    printed["model_error_points"] = grid.size();
    printed["model_error_points_with_jump_up"] = chatter_points;
  }
  printed["rows"] = printed_rows;
  return printed;
}

const Command<TransitionMapCliOptions>& TransitionMapCommand() {
  using O = TransitionMapCliOptions;
  static const Command<O> command = [] {
    Command<O> c{
        {.name = "transition-map",
         .python = "transition_map",
         .description =
             "Table 2: classify each recruitment transition (none, jump up/down, dwell; docs/model.md section 9) of "
             "batch\nand orderly bundles for the eight controller-model scenarios, from exact one-sided limits of the "
             "output\nforce. Writes DIR/transition_map.json and DIR/transition_map.csv."},
        BundleMapRows<O>(&O::bundle_file, &O::actuator_file, &O::strain, &O::psys_kPa, &O::units, 2, &O::c_SF)};
    const NumericRange positive{0.0, 1e300, true};
    c.options.push_back(MapHysteresisRow<O>(&O::hysteresis));
    c.options.push_back(ResistanceRow<O>(&O::resistance));
    c.options.push_back(OutRow<O>(&O::out_dir, "output folder"));
    c.options.push_back({{.flag = "--model-error-grid",
                          .python = "model_error_grid",
                          .help = "also classify over s_eps x s_F (DIR/transition_map_model_error.csv)"},
                         &O::model_error_grid});
    c.options.push_back({{.flag = "--grid-points",
                          .python = "grid_points",
                          .help = "model-error grid: points per axis",
                          .range = NumericRange{2, 1001}},
                         &O::grid_points});
    c.options.push_back({{.flag = "--scale-min",
                          .python = "scale_min",
                          .help = "model-error grid: lowest s_eps and s_F",
                          .unit = "-",
                          .range = positive},
                         &O::scale_min});
    c.options.push_back({{.flag = "--scale-max",
                          .python = "scale_max",
                          .help = "model-error grid: highest s_eps and s_F",
                          .unit = "-",
                          .range = positive},
                         &O::scale_max});
    return c;
  }();
  return command;
}

CommandEntry TransitionMapEntry() {
  return MakeEntry<TransitionMapCliOptions>(
      TransitionMapCommand(), [](const TransitionMapCliOptions& o, const RunContext& c) {
        return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunTransitionMap(o, f); });
      });
}

}  // namespace famvr::commands
