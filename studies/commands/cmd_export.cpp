// famvr export --mat OUT.mat DIR: every table and summary of a famvr output folder in one
// MAT-file for MATLAB (studies/export/mat_export.h).

#include <iostream>
#include <memory>

#include "base/input_error.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/export/mat_export.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"

namespace famvr::commands {

nlohmann::json RunExport(const ExportCommandOptions& o) {
  if (o.mat_file.empty()) throw InputError("export: --mat OUT.mat is required");
  const MatExportSummary s = ExportFolderToMat(o.dir, o.mat_file);
  std::cerr << "famvr: export: " << s.files.size() << " files of " << o.dir << " -> " << o.mat_file << "\n";
  nlohmann::json summary = {{"mat", o.mat_file}, {"files", s.files}, {"variables", s.variables}};
  // The MAT-file's record OUT.mat.json (summary, input folder, provenance with the files read), so
  // `famvr rerun OUT.mat` repeats it (issue 29); the exporter skips such records in DIR.
  nlohmann::json record = summary;
  record["inputs"] = {{"dir", o.dir}};
  record["provenance"] = Provenance(record["inputs"]);
  const std::string record_file = OutputRecordPath(o.mat_file);
  WriteFileAtomically(record_file, record.dump(2) + "\n");
  summary["record"] = record_file;
  return summary;
}

const Command<ExportCommandOptions>& ExportCommand() {
  using O = ExportCommandOptions;
  static const Command<O> command{
      {.name = "export",
       .python = "export_mat",
       .description =
           "Write every table (*.csv) and summary (*.json) of a famvr output folder into one MAT-file (--mat):\n"
           "one struct per file, a field per column (names made MATLAB identifiers, units kept in them), and\n"
           "famvr_names with the original names. In MATLAB: s = load('OUT.mat'); plot(s.results.efficiency)."},
      {
          {{.flag = "--mat",
            .python = "mat",
            .help = "MAT-file to write (level 5, written atomically)",
            .required = true,
            .path = true},
           &O::mat_file},
          {{.flag = "DIR",
            .python = "dir",
            .help = "famvr output folder (searched recursively)",
            .required = true,
            .path = true},
           &O::dir},
      }};
  return command;
}

CommandEntry ExportEntry() {
  return MakeEntry<ExportCommandOptions>(ExportCommand(), [](const ExportCommandOptions& o, const RunContext&) {
    return CommandRun{.summary = RunExport(o)};
  });
}

}  // namespace famvr::commands
