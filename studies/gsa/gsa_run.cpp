#include "studies/gsa/gsa_run.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "base/csv.h"
#include "base/input_error.h"
#include "core/simulator.h"
#include "studies/distributed/mpi_session.h"
#include "studies/gsa/flat_tables.h"
#include "studies/gsa/gsa_writers.h"
#include "studies/gsa/test_functions.h"
#include "studies/io/atomic_file.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_metrics.h"

namespace famvr {

namespace {

using nlohmann::json;

/// One simulation's outputs in GsaMetrics order (the kGsaColumn metrics, then with `resistive`
/// the kGsaResistiveColumn ones; studies/sweep/simulation_metrics.h).
std::vector<double> SimulationOutputs(const SimulationResult& r, bool resistive) {
  static const std::vector<SimulationMetric> columns = SimulationMetricsWith(kGsaColumn);
  static const std::vector<SimulationMetric> resistive_columns = SimulationMetricsWith(kGsaResistiveColumn);
  std::vector<double> values;
  values.reserve(columns.size() + resistive_columns.size());
  for (const SimulationMetric& m : columns) values.push_back(m.value(r));
  if (resistive) {
    for (const SimulationMetric& m : resistive_columns) values.push_back(m.value(r));
  }
  return values;
}

}  // namespace

std::vector<SweepMetric> GsaMetrics(const GsaStudy& study) {
  if (study.gsa.model != GsaModel::kSimulation) return {{"y", SweepMetricKind::kReal}};
  std::vector<SweepMetric> metrics = SimulationSweepMetricsWith(kGsaColumn);
  if (study.resistive_columns) {
    for (const SweepMetric& m : SimulationSweepMetricsWith(kGsaResistiveColumn)) metrics.push_back(m);
  }
  return metrics;
}

GsaAnalysis AnalyzeGsaTable(const GsaStudy& study, const DesignTable& table, const std::string& where, int threads,
                            const std::string& famvr_version) {
  GsaAnalysis analysis;
  analysis.estimates = EstimateGsa(study, table, where, threads);
  analysis.tables = GsaIndexTables(analysis.estimates);
  analysis.famvr_version = famvr_version;
  return analysis;
}

std::vector<std::pair<std::string, std::string>> GsaAnalysisFiles(const GsaStudy& study, const GsaAnalysis& analysis) {
  std::vector<std::pair<std::string, std::string>> files = {
      {"indices.csv", GsaTableCsv(analysis.tables.indices)},
      {"convergence.csv", GsaTableCsv(analysis.tables.convergence)}};
  if (analysis.tables.indices2) files.emplace_back("indices2.csv", GsaTableCsv(*analysis.tables.indices2));
  files.emplace_back("indices.json", GsaIndicesJson(study, analysis.estimates, analysis.famvr_version).dump(2) + "\n");
  return files;
}

void WriteGsaAnalysis(const GsaStudy& study, const GsaAnalysis& analysis, const std::string& dir) {
  for (const auto& [name, contents] : GsaAnalysisFiles(study, analysis))
    WriteFileAtomically(dir + "/" + name, contents);
}

GsaAnalysis AnalyzeGsaDirectory(const GsaStudy& study, const std::string& dir, const std::string& out_dir, int threads,
                                const std::string& famvr_version) {
  const std::string path = dir + "/results.csv";
  const DesignTable table = ReadDesignCsv(path, /*allow_nonfinite=*/true);
  GsaAnalysis analysis = AnalyzeGsaTable(study, table, path, threads, famvr_version);
  WriteGsaAnalysis(study, analysis, out_dir);
  return analysis;
}

SimulationConfig GsaDesignRowConfig(const StudyRun& run, const FactorSet& factors, const json* cells,
                                    const std::string& where) {
  std::vector<std::string> fields;
  std::vector<json> values;
  std::optional<Actuator> plant;
  size_t c = 0;
  for (const Factor& f : factors.factors) {
    if (f.distribution.fit) {
      const size_t d = static_cast<size_t>(f.distribution.dimension);
      std::vector<double> z(d);
      for (size_t i = 0; i < d; ++i) z[i] = cells[c + i].get<double>();
      plant = f.distribution.fit->FromStandardNormals(z);
      if (!plant) throw InputError(where + ": the fit draw " + f.field + " is rejected (not an accepted z)");
      c += d;
    } else {
      fields.push_back(f.field);
      values.push_back(cells[c++]);
    }
  }
  SimulationConfig config = ParseSimulationConfig(StudyAtPoint(run.spec, fields, values), where);
  if (plant) {
    if (!config.controller_nominal) config.controller_nominal = config.truth;
    config.truth = *plant;
  }
  return config;
}

namespace {

/// A test-function study (Ishigami, G): the design as flat doubles, the function evaluated in
/// process (a point costs nanoseconds: no partial file or work queue, whose per-point cost would
/// dominate), the tables written by flat_tables.h with the bytes the sweep writer would give.
GsaRunSummary RunTestFunctionGsa(const GsaStudy& study, const GsaRunOptions& options, const UnitDesign& unit) {
  const GsaSettings& s = study.gsa;
  const int threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  const size_t rows = unit.rows, d = s.factors.size();
  FlatColumns x;
  x.fields = s.factors.columns();
  x.values.resize(rows * d);
  for (const Factor& f : s.factors.factors) {
    if (!f.distribution.quantile || f.distribution.dimension != 1) {
      throw std::logic_error("gsa: a test function's factors are one-coordinate numeric distributions");
    }
  }
  const long count = static_cast<long>(rows);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long r = 0; r < count; ++r) {
    const double* u = unit.row(static_cast<size_t>(r));
    double* v = x.values.data() + static_cast<size_t>(r) * d;
    for (size_t i = 0; i < d; ++i)
      v[i] = s.factors.factors[i].distribution.quantile(u[s.factors.factors[i].first_column]);
  }
  GsaRunSummary summary;
  summary.design_rows = rows;
  const std::string design_csv = options.out_dir + "/design.csv", results_csv = options.out_dir + "/results.csv";
  MpiSession::OnRoot([&] {
    if (options.in_memory) return;
    EnsureDirectory(options.out_dir);
    WriteFileAtomically(options.out_dir + "/study.json", study.resolved.dump(2) + "\n");
  });
  if (options.in_memory && options.design_only) {
    std::ostringstream design;
    WriteFlatCsvs(design, x, nullptr, nullptr, threads);
    summary.design_files = {{"study.json", study.resolved.dump(2) + "\n"}, {"design.csv", design.str()}};
    return summary;
  }
  if (options.design_only || options.shard.count > 1) {
    MpiSession::OnRoot([&] {
      WriteFileAtomicallyWith(design_csv, [&](std::ostream& out) { WriteFlatCsvs(out, x, nullptr, nullptr, threads); });
    });
    if (options.design_only) return summary;
    throw InputError("gsa: " + study.file + ": a test-function study runs in one piece; --shard is for simulations");
  }
  const auto start = std::chrono::steady_clock::now();
  FlatColumns y;
  y.fields = {"y"};
  y.values.resize(rows);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long r = 0; r < count; ++r) {
    const double* v = x.values.data() + static_cast<size_t>(r) * d;
    y.values[r] = s.model == GsaModel::kIshigami ? Ishigami(v[0], v[1], v[2]) : SobolG(v, s.g_a);
  }
  SweepResult& result = summary.sweep;
  result.threads = threads;
  result.shard_points = result.evaluated_points = rows;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.ran = true;
  if (!MpiSession::is_root()) return summary;
  SweepTable t;
  t.study_id = study.study_id;
  t.study_file = study.file;
  t.kind = SweepSpaceKind::kPoints;
  t.shape = {rows};
  t.total_points = rows;
  t.fields = x.fields;
  t.metrics = GsaMetrics(study);
  // design.csv and results.csv in one pass (a row's values formatted once), results.json after.
  if (!options.in_memory) {
    WriteFileAtomicallyWith(design_csv, [&](std::ostream& design) {
      WriteFileAtomicallyWith(results_csv, [&](std::ostream& out) { WriteFlatCsvs(design, x, &out, &y, threads); });
    });
    WriteFileAtomicallyWith(options.out_dir + "/results.json",
                            [&](std::ostream& out) { WriteFlatResultsJson(out, t, x, y, threads); });
  }

  // The analysis reads the table as --analyze reads results.csv: its y column (Sobol'), and
  // the factor values as well for Morris (the moves are checked against the study's design).
  DesignTable table;
  const bool with_factors = s.method == GsaMethod::kMorris;
  if (with_factors) table.fields = x.fields;
  table.fields.push_back("y");
  table.rows.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    std::vector<json>& cells = table.rows[r];
    cells.reserve(table.fields.size());
    if (with_factors) {
      for (size_t i = 0; i < d; ++i) cells.emplace_back(x.values[r * d + i]);
    }
    cells.emplace_back(y.values[r]);
  }
  summary.analysis = AnalyzeGsaTable(study, table, "results.csv", threads, options.famvr_version);
  if (!options.in_memory) WriteGsaAnalysis(study, summary.analysis, options.out_dir);
  summary.analyzed = true;
  return summary;
}

}  // namespace

GsaRunSummary RunGsa(const GsaStudy& study, const GsaRunOptions& options) {
  if (options.out_dir.empty() && !options.in_memory) throw InputError("gsa: an output folder is required (--out DIR)");
  if (options.in_memory && (options.shard.count > 1 || options.resume)) {
    throw InputError("gsa: --shard and --resume work on an output folder: give one (--out DIR)");
  }
  const GsaSettings& s = study.gsa;
  const UnitDesign unit = GsaUnitDesign(study);
  if (s.model != GsaModel::kSimulation) return RunTestFunctionGsa(study, options, unit);
  std::vector<std::vector<json>> values = GsaDesignValues(study, unit);
  const std::vector<std::string> factor_fields = s.factors.columns();  // a group: one column per coordinate
  GsaRunSummary summary;
  summary.design_rows = values.size();
  MpiSession::OnRoot([&] {
    if (options.in_memory) return;
    EnsureDirectory(options.out_dir);
    WriteFileAtomically(options.out_dir + "/study.json", study.resolved.dump(2) + "\n");
    WriteFileAtomically(options.out_dir + "/design.csv", DesignCsv({factor_fields, values, {}}));
  });
  if (options.in_memory && options.design_only) {
    summary.design_files = {{"study.json", study.resolved.dump(2) + "\n"},
                            {"design.csv", DesignCsv({factor_fields, values, {}})}};
  }
  if (options.design_only) return summary;

  // The sweep space: every run of the study x every row of the design (run-major).
  SweepSpace space;
  space.kind = SweepSpaceKind::kPoints;
  if (study.named_runs) space.fields.push_back("run");
  space.fields.insert(space.fields.end(), factor_fields.begin(), factor_fields.end());
  const size_t run_count = std::max<size_t>(1, study.runs.size());
  space.points.reserve(run_count * values.size());
  for (size_t r = 0; r < run_count; ++r) {
    for (const std::vector<json>& row : values) {
      if (study.named_runs) {
        std::vector<json> point;
        point.reserve(row.size() + 1);
        point.push_back(study.runs[r].name);
        point.insert(point.end(), row.begin(), row.end());
        space.points.push_back(std::move(point));
      } else {
        space.points.push_back(row);
      }
    }
  }
  space.shape = {space.points.size()};
  values.clear();
  values.shrink_to_fit();

  SweepOptions sweep;
  sweep.space = std::move(space);
  sweep.metrics = GsaMetrics(study);
  sweep.steps_metric = "steps";
  sweep.out_dir = options.out_dir;
  sweep.in_memory = options.in_memory;
  sweep.study_id = study.study_id;
  sweep.study_file = study.file;
  sweep.threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  sweep.resume = options.resume;
  sweep.shard = options.shard;
  sweep.progress_label = "gsa";
  sweep.progress = options.progress && MpiSession::is_root();
  sweep.progress_terminal = options.progress_terminal;
  const size_t offset = study.named_runs ? 1 : 0;
  const size_t rows = summary.design_rows;
  sweep.evaluate = [&study, offset, rows](size_t point, const std::vector<json>& v) {
    const StudyRun& run = study.runs[point / rows];
    const std::string where = study.file + (study.named_runs ? " run " + run.name : std::string()) + " design row " +
                              std::to_string(point % rows);
    return SimulationOutputs(Simulate(GsaDesignRowConfig(run, study.gsa.factors, v.data() + offset, where)),
                             study.resistive_columns);
  };
  summary.sweep = RunSweep(sweep);
  summary.ran = true;
  if (options.shard.count > 1 || !MpiSession::is_root()) return summary;

  // The analysis reads the table as --analyze reads results.csv.
  const SweepTable& t = summary.sweep.table;
  DesignTable table;
  table.fields = t.fields;
  for (const SweepMetric& m : t.metrics) table.fields.push_back(m.name);
  table.rows.reserve(t.rows.size());
  for (const SweepRow& row : t.rows) {
    std::vector<json> cells = row.values;
    for (double m : row.metrics) cells.emplace_back(m);
    table.rows.push_back(std::move(cells));
  }
  summary.analysis = AnalyzeGsaTable(study, table, "results.csv", sweep.threads, options.famvr_version);
  if (!options.in_memory) WriteGsaAnalysis(study, summary.analysis, options.out_dir);
  summary.analyzed = true;
  return summary;
}

}  // namespace famvr
