#pragma once
// One declaration per command option (issue 27). A command is its options struct plus one
// table of Option rows: the CLI flag, the Python keyword, the member it fills, its unit, range,
// choices and help text. Everything else is derived from the table:
//   - the CLI's flags and --help (studies/cli/cli_adapter.*),
//   - the Python keywords, their defaults and signatures (python/famvr_module.cpp, famvr/__init__.py),
//   - famvr.defaults(CMD), and the generated docs/input_ranges.md section on commands.
// Both front ends hand the command its arguments as one JSON object {keyword: value} and the
// table turns it into the options struct (FromArguments): one set of checks, one set of messages.
//
// No CLI11 or pybind11 here: this layer is shared by both front ends, which do not depend on
// each other.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "base/input_error.h"
#include "studies/io/numeric_field.h"

namespace famvr::commands {

/// A value of the wrong type (a text for a number, a number for a bool): the Python module
/// raises TypeError for it; otherwise an InputError like every bad value.
struct ArgumentTypeError : InputError {
  using InputError::InputError;
};

/// A study argument: a study file, or (Python) the study itself given as an object; `resolve`:
/// the command expects the object's relative paths resolved against the current folder.
template <typename O>
struct StudyMembers {
  std::string O::*file{};
  std::optional<nlohmann::json> O::*json{};
  bool resolve{};
};

/// The member an option fills. std::optional members have no default (null); vectors are lists
/// (repeatable flags on the CLI).
template <typename O>
using Member = std::variant<bool O::*, int O::*, long O::*, std::uint64_t O::*, double O::*, std::string O::*,
                            std::optional<int> O::*, std::optional<long> O::*, std::optional<double> O::*,
                            std::optional<std::string> O::*, std::vector<int> O::*, std::vector<double> O::*,
                            std::vector<std::string> O::*, StudyMembers<O>>;

/// What the front ends show of an option's type ("flag", "int", "real", "text", "path",
/// "int list", "real list", "text list", "study").
enum class OptionKind { kFlag, kInt, kUInt64, kReal, kText, kPath, kIntList, kRealList, kTextList, kPathList, kStudy };

/// What an option is, apart from the member it fills (a plain struct: the tables initialise it
/// by designated initializers, which GCC 12 cannot do for a class template's defaulted members).
/// `flag` is "--psys-kPa" (a positional argument: no dashes, e.g. "dirs"); `python` is the
/// keyword of the Python call ("psys_kPa"), the flag in snake_case.
struct OptionInfo {
  std::string flag{};
  std::string python{};
  std::string help{};
  std::string unit{};                   ///< "kPa", "s", "N", "-" (dimensionless); empty: not a quantity
  std::optional<NumericRange> range{};  ///< numbers (every element of a list)
  std::vector<std::string> choices{};   ///< text: one of these
  bool required = false;                ///< on the command line (Python: by the signature; `out` never)
  bool path = false;                    ///< text naming a file or folder (shown as PATH)
  std::vector<std::string> excludes{};  ///< flags that cannot be given with this one
};

/// One option of one command: what it is, and the member of O it fills.
template <typename O>
struct Option : OptionInfo {
  Member<O> member;
};

/// What a command is: its CLI name ("control-map"), Python name ("control_map") and the
/// description --help prints.
struct CommandInfo {
  std::string name{};
  std::string python{};
  std::string description{};
};

/// One command: what it is, and its option table.
template <typename O>
struct Command : CommandInfo {
  std::vector<Option<O>> options;
};

/// The kind of an option, from its member type.
template <typename O>
OptionKind KindOf(const Option<O>& option);

/// {python keyword: default} of a command: the values of a default-constructed O (null for
/// options without a default).
template <typename O>
nlohmann::json Defaults(const Command<O>& command);

/// The options struct from {python keyword: value}: missing or null keys keep the default; an
/// unknown key, a value of the wrong type, a non-finite number or one outside its range, a text
/// not among its choices throws InputError naming the flag (cli) or keyword (python) and the value.
/// `texts` (the CLI): {keyword: the value as typed}, shown in messages instead of the parsed value.
template <typename O>
O FromArguments(const Command<O>& command, const nlohmann::json& arguments, bool python_names,
                const nlohmann::json* texts = nullptr);

/// Every option's description (flag, python, kind, unit, range, choices, default, help,
/// required) as JSON: what the Python module and the docs page are generated from.
template <typename O>
nlohmann::json Describe(const Command<O>& command);

/// The name of an option in messages: its flag (CLI) or its keyword (Python).
template <typename O>
const std::string& MessageName(const Option<O>& option, bool python_names) {
  return python_names ? option.python : option.flag;
}

/// Text of a kind for --help and the docs ("INT", "FLOAT", "TEXT", "PATH", ...).
const char* KindText(OptionKind kind);

}  // namespace famvr::commands

#include "studies/commands/option_table_impl.h"
