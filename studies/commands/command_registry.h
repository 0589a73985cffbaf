#pragma once
// The command layer shared by the front ends (issue 27): every famvr command, declared once as
// its option table (option_table.h) and a run function. The CLI (studies/cli/) registers the
// entries' flags with CLI11 and prints what a run returns; the Python module (python/) turns
// keyword arguments into the same JSON object and the run's result into dicts and arrays. The
// two front ends do not depend on each other, and neither declares an option.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/input_files.h"
#include "studies/commands/option_table.h"
#include "studies/commands/output_folder.h"

namespace famvr::commands {

/// One column of an in-memory table: numbers (kind "real", "integer" or "boolean", NaN for a
/// missing value) or JSON values (kind "value": texts, mixed cells).
struct Column {
  std::string name{};
  std::string kind = "real";
  std::vector<double> numbers{};
  std::vector<nlohmann::json> values{};
};

/// A table a command returns in memory (a simulated run's trace, a sweep's results).
struct Table {
  std::string name{};
  std::vector<Column> columns{};
};

/// How a front end runs a command.
struct RunContext {
  bool python_names = false;  ///< messages name Python keywords (true) or CLI flags (false)
  bool progress = true;       ///< progress lines on stderr (the CLI: yes; Python: only when asked)
  bool in_memory = false;     ///< results returned in memory too (Python); files only where a folder is given
  const nlohmann::json* texts = nullptr;  ///< the CLI: {keyword: the value as typed}, for messages
};

/// What a run gives its front end.
struct CommandRun {
  nlohmann::json summary{};                    ///< the run's summary (paths written, counts, results)
  bool print = true;                           ///< the CLI prints the summary on stdout (false: nothing)
  int exit_code = 0;                           ///< a command's own code (rerun: 3 = differs)
  std::map<std::string, std::string> files{};  ///< in_memory: file name -> contents, as they would be written
  std::vector<Table> tables{};                 ///< typed tables (simulate's traces, sweep's results)
};

/// One command of the registry.
struct CommandEntry {
  std::string name{};         ///< CLI subcommand, "control-map"
  std::string python{};       ///< Python function, "control_map"
  std::string description{};  ///< --help text
  nlohmann::json options{};   ///< Describe(): flag, python, kind, unit, range, default, help per option
  nlohmann::json defaults{};  ///< {python keyword: default}
  /// Runs the command on {python keyword: value} (validated by the option table).
  std::function<CommandRun(const nlohmann::json& arguments, const RunContext& context)> run;
};

/// Every command, in the order `famvr --help` lists them.
const std::vector<CommandEntry>& AllCommands();

/// The command with this CLI or Python name, or nullptr.
const CommandEntry* FindCommand(const std::string& name);

/// Throws InputError naming OMP_NUM_THREADS and its value unless it is unset or a list of whole
/// numbers >= 1 ("4", "4,2": OpenMP's syntax); libgomp only notes a bad value and runs on.
/// Every command with a --threads option checks it before it runs.
void CheckThreadsEnvironment();

/// An entry from a static option table and its run function (which may adjust the options it is
/// given, e.g. to the front end's progress setting, without copying them).
template <typename O>
CommandEntry MakeEntry(const Command<O>& command, std::function<CommandRun(O&, const RunContext&)> run) {
  CommandEntry e;
  e.name = command.name;
  e.python = command.python;
  e.description = command.description;
  e.options = Describe(command)["options"];
  e.defaults = Defaults(command);
  e.run = [&command, run = std::move(run)](const nlohmann::json& arguments, const RunContext& context) {
    ForgetInputsRead();  // this run's provenance lists the files this run reads (base/input_files.h)
    for (const Option<O>& option : command.options) {
      if (option.flag == "--threads") CheckThreadsEnvironment();
    }
    O options = FromArguments(command, arguments, context.python_names, context.texts);
    return run(options, context);
  };
  return e;
}

/// Runs `run(folder)` with the command's output folder: `dir`, or memory when the front end wants
/// the results in memory and gave no folder; the files kept in memory go to the result.
template <typename Run>
CommandRun RunInFolder(const std::string& dir, const RunContext& context, bool print, Run run) {
  OutputFolder folder = context.in_memory && dir.empty() ? OutputFolder::InMemory() : OutputFolder(dir);
  if (context.in_memory) folder.KeepCopies();
  CommandRun result{.summary = run(folder), .print = print};
  result.files = std::move(folder.files());
  return result;
}

/// A value as a command line writes it: text as is, numbers in shortest round-trip form, a list
/// comma-joined, null as "" (the CLI's --help defaults, CommandLineOf, the docs page).
std::string ArgumentText(const nlohmann::json& v);

/// The famvr command line that repeats a run of `entry` on `arguments` ({"famvr", name, flags
/// and values...}, numbers in shortest round-trip form), recorded in the outputs' provenance of a
/// Python call so that `famvr rerun` can repeat it; empty when no command line can (a study
/// given as an object).
std::vector<std::string> CommandLineOf(const CommandEntry& entry, const nlohmann::json& arguments);

/// docs/input_ranges.md's section "Command options", generated from the tables (a test fails
/// when the committed page differs).
std::string CommandOptionsMarkdown();

}  // namespace famvr::commands
