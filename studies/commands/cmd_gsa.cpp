// famvr gsa: global sensitivity analysis (issue 14; docs/model.md sections 14, 15):
// Sobol' indices (Saltelli design, X12-X14) or Morris screening (X15) of
// efficiency, IAE, max |e|, switches, reversals and chatter, on the sweep engine
// (parallel, resumable, shardable, MPI like `famvr sweep`).

#include <iostream>
#include <memory>

#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/common/progress.h"
#include "studies/distributed/mpi_session.h"
#include "studies/gsa/gsa_run.h"
#include "studies/io/json_fields.h"
#include "studies/io/provenance.h"
#include "studies/sweep/sweep_results.h"

namespace famvr::commands {

namespace {

void PrintAnalysis(const GsaAnalysis& analysis, const std::string& dir) {
  std::cerr << GsaConsoleReport(analysis.estimates, dir);
}

/// DIR/provenance.json: what `famvr rerun DIR` repeats (not in memory: a Python call without
/// `out` has no folder to repeat). Apart from indices.json, whose bytes must not depend on the
/// command line (threads, output folder, resume).
void WriteProvenance(OutputFolder& folder, const nlohmann::json& provenance) {
  if (!folder.in_memory()) folder.WriteJson("provenance.json", {{"provenance", provenance}});
}

nlohmann::json Written(const std::string& dir, std::initializer_list<const char*> names) {
  nlohmann::json files = nlohmann::json::array();
  for (const char* name : names) files.push_back(dir + "/" + name);
  return files;
}

}  // namespace

nlohmann::json RunGsaCommand(const GsaCommandOptions& o, OutputFolder& folder) {
  const bool root = MpiSession::is_root();
  if (!o.analyze_dir.empty()) {
    if (o.resume || o.design_only || o.shard != "0/1") {
      throw InputError("gsa: --analyze DIR only reads DIR/results.csv; it takes no --resume, --design-only or --shard");
    }
    const GsaStudy study =
        o.study_file.empty() ? ParseGsaStudy(ReadJsonFile(o.analyze_dir + "/study.json"), o.analyze_dir + "/study.json")
                             : LoadGsaStudy(o.study_file);
    const std::string out = o.out_dir.empty() ? o.analyze_dir : o.out_dir;
    if (!root) return {};
    // Provenance (issue 29): `famvr rerun` repeats the analysis of the same DIR/results.csv.
    const nlohmann::json provenance =
        o.study_file.empty() ? Provenance({{"study", study.resolved}, {"results", o.analyze_dir + "/results.csv"}})
                             : Provenance({{"study", study.resolved}, {"results", o.analyze_dir + "/results.csv"}},
                                          {{"--study", ProvenanceJsonFile(o.study_file, study.resolved)}});
    const GsaAnalysis analysis = AnalyzeGsaDirectory(study, o.analyze_dir, out,
                                                     o.threads > 0 ? o.threads : DefaultSweepThreads(), FAMVR_VERSION);
    WriteProvenance(folder, provenance);
    PrintAnalysis(analysis, out);
    for (const auto& [name, contents] : GsaAnalysisFiles(study, analysis)) folder.Record(name, contents);
    return {{"out", out},
            {"analyzed", true},
            {"files", Written(out, {"indices.csv", "convergence.csv", "indices.json", "provenance.json"})}};
  }
  if (o.study_file.empty()) throw InputError("gsa: --study FILE is required (or --analyze DIR)");
  if (o.out_dir.empty() && !folder.in_memory()) throw InputError("gsa: --out DIR is required");
  const GsaStudy study = LoadGsaStudy(o.study_file);
  GsaRunOptions options;
  options.out_dir = o.out_dir;
  options.in_memory = folder.in_memory();
  options.threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  options.resume = o.resume;
  options.shard = ParseSweepShard(o.shard);
  options.design_only = o.design_only;
  options.progress_terminal = ProgressReporter::StderrIsTerminal();
  options.famvr_version = FAMVR_VERSION;
  const size_t runs = std::max<size_t>(1, study.runs.size());
  if (root) {
    std::cerr << "famvr: gsa: " << study.file << ": " << (study.gsa.method == GsaMethod::kSobol ? "Sobol'" : "Morris")
              << ", " << study.gsa.factors.size() << " factors, " << study.design_rows() << " design rows"
              << (runs > 1 ? " x " + std::to_string(runs) + " runs" : std::string()) << " -> " << o.out_dir << "\n";
  }
  const GsaRunSummary summary = RunGsa(study, options);
  if (!root) return {};
  // Provenance (issue 29) of every folder: a run, a design, a shard.
  WriteProvenance(
      folder, Provenance({{"study", study.resolved}}, {{"--study", ProvenanceJsonFile(o.study_file, study.resolved)}}));
  nlohmann::json out = {{"out", o.out_dir}, {"design_rows", summary.design_rows}, {"analyzed", summary.analyzed}};
  if (o.design_only) {
    for (const auto& [name, contents] : summary.design_files) folder.Record(name, contents);
    std::cerr << "famvr: gsa: wrote " << o.out_dir << "/design.csv (" << summary.design_rows << " rows) and "
              << o.out_dir << "/study.json\n";
    out["files"] = Written(o.out_dir, {"study.json", "design.csv", "provenance.json"});
    return out;
  }
  std::cerr << "famvr: " << summary.sweep.BriefReport() << "\n";
  if (!summary.analyzed) {
    std::cerr << "famvr: gsa: shard " << options.shard.Text() << " written to " << o.out_dir
              << "; join the shards with famvr merge, then run famvr gsa --analyze DIR\n";
    out["files"] = Written(o.out_dir, {"study.json", "design.csv", "results.csv", "results.json", "provenance.json"});
    return out;
  }
  PrintAnalysis(summary.analysis, o.out_dir);
  for (const auto& [name, contents] : GsaAnalysisFiles(study, summary.analysis)) folder.Record(name, contents);
  out["files"] = Written(o.out_dir, {"study.json", "design.csv", "results.csv", "results.json", "indices.csv",
                                     "convergence.csv", "indices.json", "provenance.json"});
  return out;
}

const Command<GsaCommandOptions>& GsaCommand() {
  using O = GsaCommandOptions;
  static const Command<O> command{
      {.name = "gsa",
       .python = "gsa",
       .description =
           "Global sensitivity analysis (docs/model.md sections 14, 15): Sobol' indices S1 / ST with bootstrap 95 %\n"
           "intervals (Saltelli design) or Morris screening (mu, mu*, sigma) of efficiency, IAE_rad_s,\n"
           "max_abs_error_deg, switches, reversals and chatter over the study's \"gsa\".\"factors\" (distributions), "
           "or of\n"
           "the Ishigami / G test functions. Writes DIR/study.json, design.csv, results.csv/.json (every run),\n"
           "indices.csv, convergence.csv and indices.json (\"second_order\": true adds S_ij in indices2.csv);\n"
           "resumable (--resume) and shardable like famvr sweep."},
      {
          {{.flag = "--study",
            .python = "study",
            .help = "gsa study file (JSON): a simulation study plus \"gsa\"",
            .path = true},
           &O::study_file},
          OutRow(&O::out_dir, "output folder (created)", false),
          ThreadsRow(&O::threads, "OpenMP threads"),
          {{.flag = "--resume", .python = "resume", .help = "continue an interrupted run from DIR/results.partial.csv"},
           &O::resume},
          {{.flag = "--shard",
            .python = "shard",
            .help = "evaluate only points K, K+M, ... (0 <= K < M); join with famvr merge, then --analyze"},
           &O::shard},
          {{.flag = "--design-only",
            .python = "design_only",
            .help = "write DIR/design.csv (a points_file for any sweep) and stop"},
           &O::design_only},
          {{.flag = "--analyze",
            .python = "analyze",
            .help = "recompute the indices from DIR/results.csv (famvr's or another tool's; the study from --study "
                    "or DIR/study.json)",
            .path = true},
           &O::analyze_dir},
      }};
  return command;
}

CommandEntry GsaEntry() {
  return MakeEntry<GsaCommandOptions>(GsaCommand(), [](const GsaCommandOptions& o, const RunContext& c) {
    // famvr gsa reports on stderr; stdout stays empty.
    return RunInFolder(o.out_dir.empty() ? o.analyze_dir : o.out_dir, c, false,
                       [&](OutputFolder& f) { return RunGsaCommand(o, f); });
  });
}

}  // namespace famvr::commands
