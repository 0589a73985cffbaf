#pragma once
// Shared pieces of the `famvr` command line: default data files, flag
// validators that reject NaN, and the error convention (famvr: error: ..., exit 2).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "core/bundle_units.h"

#include "studies/io/numeric_field.h"

namespace famvr::cli {

/// data/ of the source tree (compiled in), so defaults work from any folder.
std::string DataPath(const std::string& file_name);
inline std::string DefaultActuatorFile() { return DataPath("latex_fam.json"); }
inline std::string DefaultArmFile() { return DataPath("arm.json"); }

/// Validators that also reject NaN and infinities (CLI11's Range lets NaN through).
CLI::Validator Finite();
CLI::Validator AtLeast(double lo);             ///< finite and >= lo
CLI::Validator GreaterThan(double lo);         ///< finite and > lo
CLI::Validator Between(double lo, double hi);  ///< finite, lo < x < hi
/// Finite and inside a field's physical range (studies/io/numeric_field.h, docs/input_ranges.md).
CLI::Validator InRange(const NumericRange& range);
/// ranges::kPressurePa in kPa, for the *-kPa flags.
inline constexpr NumericRange kPressureKPa{0.0, ranges::kPressurePa.hi / 1e3, true};

/// Adds to every numeric option of `app` and its subcommands the plain-decimal check of
/// studies/io/numeric_field.h: "0x10", "010", "1e3" for an integer, " 5" are refused, 1e-320 accepted
/// (CLI11 alone reads 0x10 as 16 and 010 as 8). Called once by main after registering.
void ApplyPlainNumberChecks(CLI::App& app);

/// The flags shared by the recruitment-map commands (control-map, transition-map,
/// force-strain): --actuator (the true plant), --strain (when `strain` is not
/// null), --psys-kPa, --units (min_units .. kMaxUnitsPerBundle) and --c-sf.
/// --bundle FILE of the map commands (docs/model.md section 16).
void AddBundleFileOption(CLI::App* cmd, std::string* bundle_file);

/// The listed MUs of `--bundle FILE` for a map (none when `bundle_file` is empty); sets *units
/// to the list's N. Throws InputError (naming --bundle) when no MU produces force at `strain`
/// (NaN: not checked) up to P_sys, or the list has fewer than `min_units` MUs.
BundleList LoadMapBundle(const std::string& bundle_file, double p_sys_pa, double strain, int min_units, int* units);

/// What the map outputs record of the bundle: the file and its resolved contents.
nlohmann::json MapBundleJson(const std::string& bundle_file);

void AddBundleMapOptions(CLI::App* cmd, std::string* actuator_file, double* strain, double* psys_kPa, int* units,
                         int min_units, double* c_SF);

/// Prints a JSON value to stdout, indented.
void PrintJson(const nlohmann::json& j);

}  // namespace famvr::cli
