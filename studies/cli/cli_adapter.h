#pragma once
// The CLI front end of the command layer (studies/commands/command_registry.h): one CLI11
// subcommand per command entry, its flags made from the entry's option table. The flags' text
// is checked as plain decimal numbers here (numeric_field.h); the values then go to the
// command as one JSON object, validated by the same table as the Python keywords.

#include <CLI/CLI.hpp>

namespace famvr::cli {

/// Adds every command of the registry to `app` as a subcommand that runs it and prints its
/// summary (JSON, indented) on stdout when the command prints one. A command's own exit code
/// (famvr rerun: 3 = differs) is thrown as CLI::RuntimeError.
void AddCommands(CLI::App& app);

}  // namespace famvr::cli
