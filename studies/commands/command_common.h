#pragma once
// Shared pieces of the commands: default data files, the ranges and rows that several
// option tables share, the listed bundle of the map commands.

#include <nlohmann/json.hpp>
#include <string>

#include <optional>
#include "core/actuator.h"

#include "core/bundle_units.h"
#include "core/recruitment.h"
#include "studies/io/actuator_file.h"

#include "studies/commands/option_table.h"
#include "studies/io/numeric_field.h"

namespace famvr::commands {

/// data/ of the source tree (compiled in), so defaults work from any folder.
std::string DataPath(const std::string& file_name);
inline std::string DefaultActuatorFile() { return DataPath("latex_fam.json"); }
inline std::string DefaultArmFile() { return DataPath("arm.json"); }

/// ranges::kPressurePa in kPa, for the *-kPa options.
inline constexpr NumericRange kPressureKPa{0.0, ranges::kPressurePa.hi / 1e3, true};
/// The hysteresis band h of the switching rule, a fraction of F_max (docs/model.md X1-X3).
inline constexpr NumericRange kHysteresisRange{0.0, 1.0, false, true};
/// --threads of every command: 0 = OMP_NUM_THREADS, or all cores when it is not set.
inline constexpr NumericRange kThreadsRange{0.0, 4096.0};

/// N of the maps without --units or a listed --bundle (the study's three MUs per bundle).
inline constexpr int kDefaultMapUnits = 3;

/// The listed MUs of `--bundle FILE` for a map (none when `bundle_file` is empty); sets *units
/// to the list's N. Throws InputError (naming --bundle) when no MU produces force at `strain`
/// (NaN: not checked) up to P_sys, or the list has fewer than `min_units` MUs.
BundleList LoadMapBundle(const std::string& bundle_file, double p_sys_pa, double strain, int min_units,
                         std::optional<int>* units);

/// The inputs of a recruitment map, loaded and checked: the actuator (--actuator), P_sys [Pa]
/// (--psys-kPa, within the actuator's range), the listed MUs of --bundle (LoadMapBundle; sets
/// *units) and, for identical MUs and a finite `strain`, eps < eps_fit(P_sys).
struct MapInputs {
  ActuatorData data;
  double p_sys_pa;
  BundleList bundle;
};
MapInputs LoadMapInputs(const std::string& actuator_file, const std::string& bundle_file, double psys_kPa,
                        double strain, int min_units, std::optional<int>* units);

/// What the map outputs record of the bundle: the file and its resolved contents.
nlohmann::json MapBundleJson(const std::string& bundle_file);

// Rows that several option tables share (one wording, one range).

/// --out DIR (or FILE): where the command writes.
template <typename O>
Option<O> OutRow(std::string O::*member, std::string help, bool required = true) {
  return {{.flag = "--out", .python = "out", .help = std::move(help), .required = required, .path = true}, member};
}
/// --threads N, 0 = OMP_NUM_THREADS or all cores (the one meaning of --threads, docs/input_ranges.md).
template <typename O>
Option<O> ThreadsRow(int O::*member, std::string what = "simulation threads") {
  return {{.flag = "--threads",
           .python = "threads",
           .help = std::move(what) + " (0: OMP_NUM_THREADS, or all cores when it is not set)",
           .range = kThreadsRange},
          member};
}
/// --study FILE (or, in Python, the study itself as a dict).
template <typename O>
Option<O> StudyRow(std::string O::*file, std::optional<nlohmann::json> O::*json, bool resolve, std::string help,
                   bool required = true) {
  return {{.flag = "--study", .python = "study", .help = std::move(help), .required = required, .path = true},
          StudyMembers<O>{file, json, resolve}};
}
/// --actuator FILE.
template <typename O>
Option<O> ActuatorRow(std::string O::*member, std::string help = "actuator file (JSON)") {
  return {{.flag = "--actuator", .python = "actuator", .help = std::move(help), .path = true}, member};
}
/// --psys-kPa P: the supply pressure.
template <typename O>
Option<O> SupplyPressureRow(double O::*member, NumericRange range = kPressureKPa) {
  return {{.flag = "--psys-kPa", .python = "psys_kPa", .help = "supply pressure P_sys", .unit = "kPa", .range = range},
          member};
}
/// --hysteresis h of the map commands (X2).
template <typename O>
Option<O> MapHysteresisRow(double O::*member) {
  return {{.flag = "--hysteresis",
           .python = "hysteresis",
           .help = "hysteresis h (docs/model.md X2): h > 0 adds the falling branch, transitions k+1 -> k at "
                   "k (1 - h) F_max, and the columns hysteresis,branch",
           .unit = "-",
           .range = kHysteresisRange},
          member};
}
/// --resistance (docs/model.md section 17): the controller models the resistance of compressed
/// fixed-end MUs (X27, X28) or ignores it (E23-E25); no effect without a resistive actuator
/// or with a tendon mounting. The one declaration for transition-map, control-map,
/// force-strain and simulate (a std::string or std::optional<std::string> member).
inline OptionInfo ResistanceInfo() {
  return {.flag = "--resistance",
          .python = "resistance",
          .help =
              "the controller's model of compressed fixed-end MUs' resistance (docs/model.md section 17): "
              "modelled (X27, X28) or ignored",
          .choices = {"modelled", "ignored"}};
}
template <typename O>
Option<O> ResistanceRow(std::string O::*member) {
  return {ResistanceInfo(), member};
}
template <typename O>
Option<O> ResistanceRow(std::optional<std::string> O::*member) {
  return {ResistanceInfo(), member};
}

/// The rows of the recruitment-map commands (control-map, transition-map, force-strain):
/// --bundle, --actuator (the true plant), --strain (when given), --psys-kPa, --units
/// (min_units .. kMaxUnitsPerBundle) and --c-sf.
template <typename O>
std::vector<Option<O>> BundleMapRows(std::string O::*bundle_file, std::string O::*actuator_file, double O::*strain,
                                     double O::*psys_kPa, std::optional<int> O::*units, int min_units,
                                     double O::*c_SF) {
  std::vector<Option<O>> rows;
  rows.push_back({{.flag = "--bundle",
                   .python = "bundle",
                   .help = "bundle file (JSON) listing the MUs, {\"units\": [{\"actuator\": FILE, \"count\": N}, "
                           "...], \"order\": \"listed\"|\"size\"} (docs/model.md section 16); replaces --actuator "
                           "and --units",
                   .path = true},
                  bundle_file});
  rows.push_back(ActuatorRow(actuator_file, "actuator file (JSON), the true plant"));
  if (strain != nullptr) {
    rows.push_back({{.flag = "--strain",
                     .python = "strain",
                     .help = "strain eps of the bundle",
                     .unit = "-",
                     .range = NumericRange{ActuatorGeometry::kMinStrain, ActuatorGeometry::kMaxStrain, true, true}},
                    strain});
  }
  rows.push_back(SupplyPressureRow(psys_kPa));
  rows.push_back({{.flag = "--units",
                   .python = "units",
                   .help = "MUs per bundle N (default " + std::to_string(kDefaultMapUnits) +
                           "); not with a --bundle that lists its MUs (they give N)",
                   .range = NumericRange{static_cast<double>(min_units), static_cast<double>(kMaxUnitsPerBundle)}},
                  units});
  rows.push_back({{.flag = "--c-sf",
                   .python = "c_SF",
                   .help = "chatter safety factor c_SF on the controller's free-strain fit",
                   .unit = "-",
                   .range = ranges::kModelScale},
                  c_SF});
  return rows;
}

}  // namespace famvr::commands
