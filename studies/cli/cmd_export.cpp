// famvr export --mat OUT.mat DIR: every table and summary of a famvr output folder in one
// MAT-file for MATLAB (studies/export/mat_export.h).

#include <iostream>
#include <memory>

#include "base/input_error.h"
#include "studies/cli/cli_common.h"
#include "studies/cli/command_runs.h"
#include "studies/cli/commands.h"
#include "studies/export/mat_export.h"

namespace famvr::cli {

nlohmann::json RunExport(const ExportCommandOptions& o) {
  if (o.mat_file.empty()) throw InputError("export: --mat OUT.mat is required");
  const MatExportSummary s = ExportFolderToMat(o.dir, o.mat_file);
  std::cerr << "famvr: export: " << s.files.size() << " files of " << o.dir << " -> " << o.mat_file << "\n";
  return {{"mat", o.mat_file}, {"files", s.files}, {"variables", s.variables}};
}

void RegisterExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write every table (*.csv) and summary (*.json) of a famvr output folder into one MAT-file (--mat):\n"
      "one struct per file, a field per column (names made MATLAB identifiers, units kept in them), and\n"
      "famvr_names with the original names. In MATLAB: s = load('OUT.mat'); plot(s.results.efficiency).");
  cmd->add_option("--mat", o->mat_file, "MAT-file to write (level 5, written atomically)")->required();
  cmd->add_option("DIR", o->dir, "famvr output folder (searched recursively)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->callback([o] { PrintJson(RunExport(*o)); });
}

}  // namespace famvr::cli
