// famvr merge: joins the result folders of `famvr sweep --shard K/M` runs into
// the table a single run gives (issue 6), byte for byte.

#include <filesystem>
#include <iostream>
#include <memory>

#include "base/input_error.h"
#include "studies/cli/command_runs.h"
#include "studies/cli/commands.h"
#include "studies/io/provenance.h"
#include "studies/sweep/sweep_results.h"

namespace famvr::cli {

nlohmann::json RunMerge(const MergeCommandOptions& o) {
  if (o.inputs.empty()) throw InputError("merge: give the result folders of the shards");
  std::vector<SweepTable> parts;
  for (const std::string& dir : o.inputs) {
    std::error_code ec;
    if (std::filesystem::exists(o.out_dir, ec) && std::filesystem::equivalent(dir, o.out_dir, ec)) {
      throw InputError("merge: --out " + o.out_dir + " is one of the input folders; write the merged table elsewhere");
    }
    parts.push_back(ReadSweepTable(dir));
  }
  SweepTable merged = MergeSweepTables(parts, o.inputs);
  merged.provenance = Provenance({{"parts", [&parts] {
                                     nlohmann::json p = nlohmann::json::array();
                                     for (const SweepTable& t : parts) p.push_back(t.provenance);
                                     return p;
                                   }()}});
  WriteSweepTable(merged, o.out_dir);
  std::cerr << "merge: " << parts.size() << " parts, " << merged.rows.size() << " points of study " << merged.study_id
            << " -> " << o.out_dir << "/results.csv, " << o.out_dir << "/results.json\n";
  return {{"csv", o.out_dir + "/results.csv"},
          {"json", o.out_dir + "/results.json"},
          {"parts", parts.size()},
          {"points", merged.rows.size()}};
}

void RegisterMergeCommand(CLI::App& app) {
  auto options = std::make_shared<MergeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Join the result folders of sharded sweeps (famvr sweep --shard K/M) into the table of a single run.\n"
      "Checks that every folder holds the same study and that no point is missing or duplicated.");
  cmd->add_option("dirs", options->inputs, "result folders of the shards (each with results.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", options->out_dir, "folder for the merged results.csv and results.json")->required();
  cmd->callback([options] { RunMerge(*options); });
}

}  // namespace famvr::cli
