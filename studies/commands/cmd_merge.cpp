// famvr merge: joins the result folders of `famvr sweep --shard K/M` runs into
// the table a single run gives (issue 6), byte for byte.

#include <filesystem>
#include <iostream>
#include <memory>

#include <sstream>
#include "base/input_error.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/io/atomic_file.h"
#include "studies/io/provenance.h"

#include "studies/sweep/sweep_results.h"

namespace famvr::commands {

namespace {

nlohmann::json PartsProvenance(const std::vector<SweepTable>& parts) {
  nlohmann::json p = nlohmann::json::array();
  for (const SweepTable& t : parts) p.push_back(t.provenance);
  return Provenance({{"parts", p}});
}

/// Shards whose results.json holds no rows (issue 33): results.csv merged line by line, streamed.
nlohmann::json MergeCsvParts(const MergeCommandOptions& o, const std::vector<SweepTable>& parts, OutputFolder& folder) {
  SweepTable merged;
  const auto merge = [&](std::ostream& csv) { merged = MergeSweepCsvParts(parts, o.inputs, csv); };
  if (folder.in_memory()) {
    std::ostringstream csv;
    merge(csv);
    folder.Write("results.csv", csv.str());
  } else {
    EnsureDirectory(folder.dir());
    WriteFileAtomicallyWith(folder.dir() + "/results.csv", merge);
  }
  merged.provenance = PartsProvenance(parts);
  std::ostringstream json;
  SweepTableStreamWriter writer(merged, nullptr, &json, /*json_rows=*/false);
  writer.Finish();
  folder.Write("results.json", json.str());
  std::cerr << "merge: " << parts.size() << " parts, " << merged.total_points << " points of study " << merged.study_id
            << " -> " << o.out_dir << "/results.csv, " << o.out_dir << "/results.json\n";
  return {{"csv", o.out_dir + "/results.csv"},
          {"json", o.out_dir + "/results.json"},
          {"parts", parts.size()},
          {"points", merged.total_points}};
}

}  // namespace

nlohmann::json RunMerge(const MergeCommandOptions& o, OutputFolder& folder) {
  if (o.inputs.empty()) throw InputError("merge: give the result folders of the shards");
  std::vector<SweepTable> parts;
  for (const std::string& dir : o.inputs) {
    std::error_code ec;
    if (std::filesystem::exists(o.out_dir, ec) && std::filesystem::equivalent(dir, o.out_dir, ec)) {
      throw InputError("merge: --out " + o.out_dir + " is one of the input folders; write the merged table elsewhere");
    }
    parts.push_back(ReadSweepTable(dir));
  }
  bool rows_in_csv = false;
  for (const SweepTable& t : parts) rows_in_csv = rows_in_csv || t.rows_in_csv;
  if (rows_in_csv) return MergeCsvParts(o, parts, folder);
  SweepTable merged = MergeSweepTables(parts, o.inputs);
  merged.provenance = Provenance({{"parts", [&parts] {
                                     nlohmann::json p = nlohmann::json::array();
                                     for (const SweepTable& t : parts) p.push_back(t.provenance);
                                     return p;
                                   }()}});
  std::ostringstream csv, json;
  WriteSweepTableCsv(merged, csv);
  WriteSweepTableJson(merged, json);
  folder.Write("results.csv", csv.str());
  folder.Write("results.json", json.str());
  std::cerr << "merge: " << parts.size() << " parts, " << merged.rows.size() << " points of study " << merged.study_id
            << " -> " << o.out_dir << "/results.csv, " << o.out_dir << "/results.json\n";
  return {{"csv", o.out_dir + "/results.csv"},
          {"json", o.out_dir + "/results.json"},
          {"parts", parts.size()},
          {"points", merged.rows.size()}};
}

const Command<MergeCommandOptions>& MergeCommand() {
  using O = MergeCommandOptions;
  static const Command<O> command{
      {.name = "merge",
       .python = "merge",
       .description =
           "Join the result folders of sharded sweeps (famvr sweep --shard K/M) into the table of a single run.\n"
           "Checks that every folder holds the same study and that no point is missing or duplicated."},
      {
          {{.flag = "dirs",
            .python = "dirs",
            .help = "result folders of the shards (each with results.json)",
            .required = true,
            .path = true},
           &O::inputs},
          OutRow(&O::out_dir, "folder for the merged results.csv and results.json"),
      }};
  return command;
}

CommandEntry MergeEntry() {
  return MakeEntry<MergeCommandOptions>(MergeCommand(), [](const MergeCommandOptions& o, const RunContext& c) {
    return RunInFolder(o.out_dir, c, false, [&](OutputFolder& f) { return RunMerge(o, f); });
  });
}

}  // namespace famvr::commands
