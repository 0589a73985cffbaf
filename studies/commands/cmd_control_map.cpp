// famvr control-map: input/output maps of Figures 6 and 7 (docs/model.md section 9): the
// plant's output force versus the control signal F_tot for batch and orderly bundles and
// the eight controller-model scenarios, with the exact transition points.

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "base/input_error.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/commands/study_output.h"
#include "studies/commands/switching_options.h"
#include "studies/commands/transition_output.h"
#include "studies/io/actuator_file.h"
#include "studies/io/number_format.h"
#include "studies/io/provenance.h"
#include "studies/maps/control_map.h"

namespace famvr::commands {

namespace {
/// The memory a control map may take (its CSV text, twice while it is written).
constexpr double kMaxControlMapBytes = 1e9;
int MaxControlMapPoints(bool branches) {
  return static_cast<int>(kMaxControlMapBytes / (2.0 * 8.0 * (branches ? 2.0 : 1.0) * 110.0 * 2.0));
}
}  // namespace

nlohmann::json RunControlMap(const ControlMapCliOptions& cli, OutputFolder& folder) {
  ControlMapCliOptions o = cli;
  const auto [data, p_sys, bundle] = LoadMapInputs(o.actuator_file, o.bundle_file, o.psys_kPa, o.strain, 1, &o.units);
  ControlMapOptions options;
  options.strain = o.strain;
  options.units = *o.units;
  options.bundle = bundle;
  if (bundle.listed()) o.actuator_file = o.bundle_file;  // the CSV column names the MUs' file
  options.supply_pressure_pa = p_sys;
  options.c_SF = o.c_SF;
  options.model_resistance = o.resistance != "ignored";
  options.hysteresis = o.hysteresis;
  options.points = o.points;
  options.range_factor = o.range_factor;
  // The map is held in memory as CSV text (about 110 bytes a row, twice while it is written): refuse
  // what cannot fit, with the estimate, before computing it (as the sweeps refuse their sizes).
  {
    const double rows = 2.0 * 8.0 * (o.hysteresis > 0.0 ? 2.0 : 1.0) * o.points;  // schemes x scenarios x branches
    const double bytes = rows * 110.0 * 2.0;
    if (bytes > kMaxControlMapBytes) {
      throw InputError("--points " + std::to_string(o.points) + ": the map has " + FormatNumber(rows) +
                       " rows, about " + FormatNumber(std::round(bytes / 1e8) / 10.0) + " GB in memory (at most " +
                       FormatNumber(kMaxControlMapBytes / 1e9) + " GB); ask for fewer points (" +
                       std::to_string(MaxControlMapPoints(o.hysteresis > 0.0)) + " at most)");
    }
  }
  const std::vector<ControlMapCurve> curves = ComputeControlMap(data.actuator, options);

  std::ostringstream csv;
  // With h > 0 every row also names its branch (rising E23, falling X2); at h = 0 the map is
  // single-valued and the file keeps its layout.
  const bool branches = o.hysteresis > 0.0;
  csv << "strain,psys_Pa,units,c_SF,actuator_file,scheme,scenario,F_tot_N,output_force_N,n"
      << (branches ? ",hysteresis,branch\n" : "\n");
  const std::string prefix = CsvNumber(o.strain) + "," + CsvNumber(p_sys) + "," + std::to_string(*o.units) + "," +
                             CsvNumber(o.c_SF) + "," + CsvText(o.actuator_file) + ",";
  nlohmann::json json_curves = nlohmann::json::array();
  for (const ControlMapCurve& c : curves) {
    const std::string key = std::string(SchemeName(c.scheme)) + "," + std::string(ScenarioKey(c.scenario)) + ",";
    for (size_t i = 0; i < c.control_signal_n.size(); ++i) {
      csv << prefix << key << CsvNumber(c.control_signal_n[i]) << "," << CsvNumber(c.output_force_n[i]) << ","
          << c.state[i];
      if (branches) csv << "," << CsvNumber(o.hysteresis) << "," << MapBranchName(c.branch);
      csv << "\n";
    }
    nlohmann::json j = TransitionAnalysisJson(c.transitions);
    j["scheme"] = std::string(SchemeName(c.scheme));
    j["scenario"] = std::string(ScenarioKey(c.scenario));
    if (branches) {
      j["branch"] = std::string(MapBranchName(c.branch));
      j["hysteresis"] = o.hysteresis;
    }
    j["controller_full_bundle_force_N"] = c.controller_full_bundle_force_n;
    j["F_tot_max_N"] = c.control_signal_n.back();
    json_curves.push_back(j);
  }
  nlohmann::json out = {{"inputs",
                         {{"strain", o.strain},
                          {"psys_Pa", p_sys},
                          {"units", *o.units},
                          {"c_SF", o.c_SF},
                          {"points", o.points},
                          {"range_factor", o.range_factor},
                          {"actuator", ActuatorInputJson(o.actuator_file, data)}}},
                        {"curves", json_curves}};
  if (branches) out["inputs"]["hysteresis"] = o.hysteresis;
  if (bundle.listed() || !o.bundle_file.empty()) out["inputs"]["bundle"] = MapBundleJson(o.bundle_file);
  if (data.actuator.resistive()) out["inputs"]["resistance"] = o.resistance;  // section 17
  out["provenance"] =
      Provenance(out["inputs"], {{"--actuator", ProvenanceJsonFile(o.actuator_file, ActuatorToJson(data))}});
  const std::string csv_path = folder.Write("control_map.csv", csv.str());
  const std::string json_path = folder.WriteJson("control_map.json", out);
  return {{"csv", csv_path}, {"json", json_path}, {"curves", curves.size()}, {"points_per_curve", o.points}};
}

const Command<ControlMapCliOptions>& ControlMapCommand() {
  using O = ControlMapCliOptions;
  static const Command<O> command = [] {
    Command<O> c{
        {.name = "control-map",
         .python = "control_map",
         .description =
             "Figures 6-7: the plant's output force versus the control signal F_tot (0 to 1.05 x the controller\n"
             "model's full-bundle force) for batch and orderly bundles and the eight controller-model scenarios\n"
             "(docs/model.md sections 7, 9). Writes DIR/control_map.csv and DIR/control_map.json (transition "
             "points)."},
        BundleMapRows<O>(&O::bundle_file, &O::actuator_file, &O::strain, &O::psys_kPa, &O::units, 1, &O::c_SF)};
    c.options.push_back({{.flag = "--points",
                          .python = "points",
                          .help = "samples of F_tot per curve",
                          .range = NumericRange{2, 1000000}},
                         &O::points});
    c.options.push_back({{.flag = "--range-factor",
                          .python = "range_factor",
                          .help = "F_tot up to this times the controller's full-bundle force",
                          .unit = "-",
                          .range = NumericRange{0.0, 100.0, true, true}},
                         &O::range_factor});
    c.options.push_back(MapHysteresisRow<O>(&O::hysteresis));
    c.options.push_back(ResistanceRow<O>(&O::resistance));
    c.options.push_back(OutRow<O>(&O::out_dir, "output folder"));
    return c;
  }();
  return command;
}

CommandEntry ControlMapEntry() {
  return MakeEntry<ControlMapCliOptions>(ControlMapCommand(), [](const ControlMapCliOptions& o, const RunContext& c) {
    return RunInFolder(o.out_dir, c, true, [&](OutputFolder& f) { return RunControlMap(o, f); });
  });
}

}  // namespace famvr::commands
