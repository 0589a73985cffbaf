#include "studies/gsa/gsa_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <span>
#include <stdexcept>

#include "base/csv.h"
#include "base/input_error.h"
#include "core/simulator.h"
#include "studies/distributed/mpi_session.h"
#include "studies/gsa/flat_tables.h"
#include "studies/gsa/morris_indices.h"
#include "studies/gsa/sobol_indices.h"
#include "studies/gsa/test_functions.h"
#include "studies/io/atomic_file.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/sampling/fit_distribution.h"
#include "studies/sampling/morris_design.h"
#include "studies/sampling/wilson_interval.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {

using nlohmann::json;

double CellNumber(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}

/// One simulation's outputs in GsaMetrics order.
std::vector<double> SimulationOutputs(const SimulationResult& r) {
  return {r.efficiency,
          r.IAE_rad_s,
          r.max_abs_error_deg,
          static_cast<double>(r.switches_plus + r.switches_minus),
          static_cast<double>(r.reversals_plus + r.reversals_minus),
          r.chatter ? 1.0 : 0.0,
          static_cast<double>(r.steps)};
}

size_t ColumnIndex(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? SIZE_MAX : static_cast<size_t>(it - columns.begin());
}

/// The subset sizes of the convergence table: N/8, N/4, N/2, N (>= 2, distinct).
std::vector<size_t> ConvergenceSizes(size_t n) {
  std::vector<size_t> sizes;
  for (size_t div : {8, 4, 2, 1}) {
    const size_t m = n / div;
    if (m >= 2 && (sizes.empty() || sizes.back() != m)) sizes.push_back(m);
  }
  return sizes;
}

/// Rows of one run, in table order.
struct RunRows {
  std::string name;  ///< "" without named runs
  std::vector<size_t> rows;
};

/// One record of indices.csv / convergence.csv / indices2.csv (base/csv.h's quoting).
std::string Csv(const std::vector<std::string>& cells) { return CsvRow(cells); }

std::string Interval(double x, double lo, double hi) {
  char text[96];
  std::snprintf(text, sizeof text, "%.3g [%.3g, %.3g]", x, lo, hi);
  return text;
}

/// Accepted and rejected `fit` draws of a Saltelli design: its 2N independent draws (the A and B
/// rows; AB_i repeat them), per fit factor.
json FitDrawReport(const GsaStudy& study, std::vector<std::string>* warnings, std::string* summary) {
  const GsaSettings& s = study.gsa;
  json report = json::array();
  bool any = false;
  for (const Factor& f : s.factors.factors) any = any || f.distribution.fit != nullptr;
  if (!any || s.method != GsaMethod::kSobol) return report;
  const UnitDesign unit = GsaUnitDesign(study);
  const size_t block = SaltelliBlockSize(s.factors.size(), s.second_order);
  for (const Factor& f : s.factors.factors) {
    if (!f.distribution.fit) continue;
    FitDrawStats stats;
    for (size_t r = 0; r < unit.rows; ++r) {
      if (r % block != 0 && r % block != block - 1) continue;
      const std::span<const double> u(unit.row(r) + f.first_column, static_cast<size_t>(f.distribution.dimension));
      stats.rejected += f.distribution.fit->FromUnit(u).rejected;
      ++stats.accepted;
    }
    const std::string& file = f.distribution.fit->file();
    report.push_back({{"factor", f.field},
                      {"fit_file", file},
                      {"draws", stats.accepted},
                      {"rejected", stats.rejected},
                      {"rejection_rate", stats.rejection_rate()},
                      {"redraw", "deterministic, seeded by the draw's own unit coordinates"}});
    *summary += "famvr: gsa: fit " + f.field + " (" + file + "): " + std::to_string(stats.rejected) +
                " rejected draws for " + std::to_string(stats.accepted) + " accepted (rejection rate " +
                FormatNumber(stats.rejection_rate()) + ")\n";
    std::string warning = stats.Warning(file);
    if (warning.rfind("warning: ", 0) == 0) warning.erase(0, 9);  // the CLI prefixes "famvr: warning: "
    if (!warning.empty()) warnings->push_back(warning);
  }
  return report;
}

}  // namespace

std::vector<SweepMetric> GsaMetrics(const GsaStudy& study) {
  if (study.gsa.model != GsaModel::kSimulation) return {{"y", SweepMetricKind::kReal}};
  return {{"efficiency", SweepMetricKind::kReal},        {"IAE_rad_s", SweepMetricKind::kReal},
          {"max_abs_error_deg", SweepMetricKind::kReal}, {"switches", SweepMetricKind::kInteger},
          {"reversals", SweepMetricKind::kInteger},      {"chatter", SweepMetricKind::kBoolean},
          {"steps", SweepMetricKind::kInteger}};
}

GsaAnalysis AnalyzeGsaTable(const GsaStudy& study, const DesignTable& table, const std::string& where, int threads,
                            const std::string& famvr_version) {
  const GsaSettings& s = study.gsa;
  const size_t d = s.factors.size();
  const std::vector<std::string> factor_names = s.factors.fields();
  const bool sobol = s.method == GsaMethod::kSobol;
  const bool second_order = sobol && s.second_order;

  // Group the rows by run.
  std::vector<RunRows> groups;
  const size_t run_column = ColumnIndex(table.fields, "run");
  if (study.named_runs) {
    if (run_column == SIZE_MAX) throw InputError(where + ": no \"run\" column (the study lists runs)");
    for (const StudyRun& run : study.runs) groups.push_back({run.name, {}});
    for (size_t i = 0; i < table.rows.size(); ++i) {
      const json& cell = table.rows[i][run_column];
      const std::string name = cell.is_string() ? cell.get<std::string>() : cell.dump();
      auto it = std::find_if(groups.begin(), groups.end(), [&](const RunRows& g) { return g.name == name; });
      if (it == groups.end()) {
        throw InputError(where + ": row " + std::to_string(i + 1) + ": run \"" + name + "\" is not a run of the study");
      }
      it->rows.push_back(i);
    }
  } else {
    groups.push_back({"", {}});
    for (size_t i = 0; i < table.rows.size(); ++i) groups[0].rows.push_back(i);
  }
  std::vector<size_t> output_columns;
  for (const std::string& out : s.outputs) {
    const size_t c = ColumnIndex(table.fields, out);
    if (c == SIZE_MAX) throw InputError(where + ": no column \"" + out + "\" (an output of the study)");
    output_columns.push_back(c);
  }
  std::vector<size_t> factor_columns;
  if (!sobol) {
    for (const std::string& f : factor_names) {
      const size_t c = ColumnIndex(table.fields, f);
      if (c == SIZE_MAX) throw InputError(where + ": no column \"" + f + "\" (Morris needs the factor values)");
      factor_columns.push_back(c);
    }
  }
  const size_t block = sobol ? SaltelliBlockSize(d, second_order) : d + 1;
  for (const RunRows& g : groups) {
    // Exactly the study's design: its N (or r) is recorded in indices.json, and a second-order
    // study would otherwise read a first-order table's blocks of d + 2 rows as blocks of 2d + 2.
    if (g.rows.size() != study.design_rows()) {
      throw InputError(where + ": " + std::to_string(g.rows.size()) + " rows" +
                       (g.name.empty() ? std::string() : " of run " + g.name) + " is not " +
                       (!sobol         ? "r (d + 1)"
                        : second_order ? "N (2d + 2) (second_order)"
                                       : "N (d + 2)") +
                       " = " + std::to_string(study.design_rows()) + " for " +
                       (sobol ? "N = " + std::to_string(s.N) : "r = " + std::to_string(s.trajectories)) +
                       ", d = " + std::to_string(d) + " factors");
    }
  }

  // Morris moves: exact from the study's own design when the table holds it, else from the values.
  std::optional<std::vector<MorrisStep>> own_steps;
  std::vector<std::vector<json>> own_values;
  if (!sobol) {
    const UnitDesign unit = GsaUnitDesign(study);
    own_values = GsaDesignValues(study, unit);
    own_steps = MorrisStepsFromUnitDesign(unit, s.factors);
  }

  GsaAnalysis analysis;
  const bool with_run = study.named_runs;
  std::vector<std::string> header;
  if (with_run) header.push_back("run");
  header.insert(header.end(), {"output", "factor"});
  if (sobol) {
    header.insert(header.end(), {"S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high"});
  } else {
    header.insert(header.end(), {"mu", "mu_star", "sigma", "mu_star_low", "mu_star_high"});
  }
  std::vector<std::string> convergence_header = header;
  convergence_header.insert(convergence_header.begin() + (with_run ? 3 : 2), sobol ? "N" : "trajectories");
  analysis.indices_csv = Csv(header);
  analysis.convergence_csv = Csv(convergence_header);
  if (second_order) {
    std::vector<std::string> header2;
    if (with_run) header2.push_back("run");
    header2.insert(header2.end(), {"output", "factor_i", "factor_j", "S2", "S2_low", "S2_high"});
    analysis.indices2_csv = Csv(header2);
  }
  json indices = json::array(), convergence = json::array(), chatter = json::array(), indices2 = json::array();

  for (const RunRows& g : groups) {
    const size_t units = g.rows.size() / block;  // N or r
    std::vector<MorrisStep> steps;
    if (!sobol) {
      bool own = g.rows.size() == own_values.size();
      for (size_t k = 0; own && k < g.rows.size(); ++k) {
        for (size_t i = 0; own && i < d; ++i) own = table.rows[g.rows[k]][factor_columns[i]] == own_values[k][i];
      }
      if (own) {
        steps = *own_steps;
      } else {
        std::vector<std::vector<json>> values;
        for (size_t r : g.rows) {
          std::vector<json> v;
          for (size_t c : factor_columns) v.push_back(table.rows[r][c]);
          values.push_back(std::move(v));
        }
        steps = MorrisStepsFromValues(values, d, where + (g.name.empty() ? "" : " run " + g.name));
      }
    }
    for (size_t o = 0; o < s.outputs.size(); ++o) {
      const std::string& output = s.outputs[o];
      std::vector<double> y;
      y.reserve(g.rows.size());
      size_t nonfinite = 0;
      for (size_t r : g.rows) {
        y.push_back(CellNumber(table.rows[r][output_columns[o]]));
        if (!std::isfinite(y.back())) ++nonfinite;
      }
      const std::string label = output + (g.name.empty() ? "" : " [" + g.name + "]");
      if (nonfinite > 0) {
        analysis.warnings.push_back(label + ": " + std::to_string(nonfinite) + " of " + std::to_string(y.size()) +
                                    " runs are not finite (efficiency without supply energy?); its indices are NaN");
      }
      const auto prefix = [&](const std::string& factor) {
        std::vector<std::string> cells;
        if (with_run) cells.push_back(g.name);
        cells.push_back(output);
        cells.push_back(factor);
        return cells;
      };
      const auto entry = [&](const std::string& factor) {
        json e;
        if (with_run) e["run"] = g.name;
        e["output"] = output;
        e["factor"] = factor;
        return e;
      };
      // One factor's estimates at one design size: a row of convergence.csv/json, and at the full
      // size also of indices.csv/json (without the size). The columns are the JSON keys, in order.
      const auto add_row = [&](const std::string& factor, const char* size_key, size_t size, bool full,
                               std::initializer_list<std::pair<const char*, double>> named) {
        std::vector<std::string> cells = prefix(factor);
        std::vector<std::string> conv = cells;
        conv.push_back(std::to_string(size));
        json c = entry(factor);
        c[size_key] = size;
        for (const auto& [key, value] : named) {
          conv.push_back(FormatNumber(value));
          c[key] = NumberOrNull<json>(value);
        }
        analysis.convergence_csv += Csv(conv);
        convergence.push_back(c);
        if (full) {
          for (const auto& [key, value] : named) cells.push_back(FormatNumber(value));
          analysis.indices_csv += Csv(cells);
          c.erase(size_key);
          indices.push_back(c);
        }
      };
      if (sobol) {
        SaltelliOutputs split = SplitSaltelliOutputs(y, d, second_order);
        const std::vector<std::vector<double>> f_BA = std::move(split.f_BA);
        for (size_t n : ConvergenceSizes(units)) {
          SobolOptions options;
          options.rows = n;
          options.resamples = s.bootstrap;
          options.seed = s.seed;
          options.threads = threads;
          // S_ij at the full N only (indices2.csv): the convergence sizes estimate first order.
          if (n == units) split.f_BA = f_BA;
          const SobolEstimates all = EstimateSobol(split, options);
          const std::vector<SobolIndex>& est = all.first;
          for (const SobolIndex2& x : all.second) {
            std::vector<std::string> cells;
            if (with_run) cells.push_back(g.name);
            cells.insert(cells.end(), {output, factor_names[x.i], factor_names[x.k], FormatNumber(x.S2),
                                       FormatNumber(x.S2_low), FormatNumber(x.S2_high)});
            analysis.indices2_csv += Csv(cells);
            json e;
            if (with_run) e["run"] = g.name;
            e["output"] = output;
            e["factor_i"] = factor_names[x.i];
            e["factor_j"] = factor_names[x.k];
            e["S2"] = NumberOrNull<json>(x.S2);
            e["S2_low"] = NumberOrNull<json>(x.S2_low);
            e["S2_high"] = NumberOrNull<json>(x.S2_high);
            indices2.push_back(e);
          }
          for (size_t i = 0; i < d; ++i) {
            const SobolIndex& x = est[i];
            add_row(factor_names[i], "N", n, n == units,
                    {{"S1", x.S1},
                     {"S1_low", x.S1_low},
                     {"S1_high", x.S1_high},
                     {"ST", x.ST},
                     {"ST_low", x.ST_low},
                     {"ST_high", x.ST_high}});
          }
          if (n == units) {
            size_t best = 0;
            for (size_t i = 1; i < d; ++i) {
              if (est[i].ST > est[best].ST || !std::isfinite(est[best].ST)) best = i;
            }
            analysis.summary += "famvr: gsa: " + label + ": largest ST " + factor_names[best] + " " +
                                Interval(est[best].ST, est[best].ST_low, est[best].ST_high) + ", its S1 " +
                                Interval(est[best].S1, est[best].S1_low, est[best].S1_high) + "\n";
          }
          if (!all.second.empty()) {
            const auto top = std::max_element(all.second.begin(), all.second.end(), [](const auto& a, const auto& b) {
              return !(a.S2 >= b.S2);  // a NaN is never the largest
            });
            analysis.summary += "famvr: gsa: " + label + ": largest S2 " + factor_names[top->i] + " x " +
                                factor_names[top->k] + " " + Interval(top->S2, top->S2_low, top->S2_high) + "\n";
          }
        }
      } else {
        for (size_t r : ConvergenceSizes(units)) {
          MorrisOptions options;
          options.delta = MorrisDelta(s.levels);
          options.trajectories = r;
          options.resamples = s.bootstrap;
          options.seed = s.seed;
          const std::vector<MorrisIndex> est = EstimateMorrisIndices(y, steps, d, options);
          for (size_t i = 0; i < d; ++i) {
            const MorrisIndex& x = est[i];
            add_row(factor_names[i], "trajectories", r, r == units,
                    {{"mu", x.mu},
                     {"mu_star", x.mu_star},
                     {"sigma", x.sigma},
                     {"mu_star_low", x.mu_star_low},
                     {"mu_star_high", x.mu_star_high}});
          }
          if (r == units) {
            size_t best = 0;
            for (size_t i = 1; i < d; ++i) {
              if (est[i].mu_star > est[best].mu_star) best = i;
            }
            analysis.summary += "famvr: gsa: " + label + ": largest mu* " + factor_names[best] + " " +
                                Interval(est[best].mu_star, est[best].mu_star_low, est[best].mu_star_high) +
                                ", sigma " + FormatNumber(est[best].sigma) + "\n";
          }
        }
      }
      // X17: the chatter probability over the independent draws (A and B rows of a
      // Saltelli design; every row of the Morris trajectories).
      if (output == "chatter") {
        size_t chattering = 0, trials = 0;
        for (size_t k = 0; k < y.size(); ++k) {
          if (sobol && k % block != 0 && k % block != block - 1) continue;
          if (!std::isfinite(y[k])) continue;
          ++trials;
          if (y[k] > 0.5) ++chattering;
        }
        const ProportionInterval p = WilsonInterval(chattering, trials);
        json c;
        if (with_run) c["run"] = g.name;
        c["probability"] = NumberOrNull<json>(p.p);
        c["wilson_low"] = NumberOrNull<json>(p.low);
        c["wilson_high"] = NumberOrNull<json>(p.high);
        c["chattering_runs"] = chattering;
        c["runs"] = trials;
        c["draws"] = sobol ? "A and B rows (2N independent draws)" : "every row of the trajectories";
        chatter.push_back(c);
        analysis.summary += "famvr: gsa: chatter probability" + (g.name.empty() ? "" : " [" + g.name + "]") + ": " +
                            Interval(p.p, p.low, p.high) + " (Wilson 95 %, " + std::to_string(chattering) + " of " +
                            std::to_string(trials) + " draws)\n";
      }
    }
  }

  const json fit_draws = FitDrawReport(study, &analysis.warnings, &analysis.summary);

  json& j = analysis.indices_json;
  j["famvr_version"] = famvr_version;
  j["study_file"] = study.file;
  j["results"] = where;
  j["method"] = sobol ? "sobol" : "morris";
  if (sobol) {
    j["N"] = s.N;
    j["design"] = BaseSamplerName(s.design);
    j["estimators"] = {{"S1", "Saltelli et al. 2010 (docs/model.md X13)"}, {"ST", "Jansen 1999 (X14)"}};
    j["second_order"] = second_order;
    if (second_order) j["estimators"]["S2"] = "Saltelli 2002 as SALib's calc_second_order (docs/model.md section 15)";
  } else {
    j["trajectories"] = s.trajectories;
    j["levels"] = s.levels;
    j["delta"] = MorrisDelta(s.levels);
  }
  j["rows_per_run"] = groups.front().rows.size();
  j["seed"] = s.seed;
  j["bootstrap_resamples"] = s.bootstrap;
  j["confidence"] = 0.95;
  j["model"] = s.model == GsaModel::kSimulation ? json("simulation")
               : s.model == GsaModel::kIshigami ? json("ishigami")
                                                : json({{"sobol_g", s.g_a}});
  j["factors"] = s.factors.Spec();
  j["outputs"] = s.outputs;
  json runs = json::array();
  for (const RunRows& g : groups) runs.push_back(g.name);
  if (with_run) j["runs"] = runs;
  j["indices"] = indices;
  j["convergence"] = convergence;
  if (second_order) j["indices2"] = indices2;
  if (!chatter.empty()) j["chatter_probability"] = chatter;
  if (!fit_draws.empty()) j["fit_draws"] = fit_draws;
  j["warnings"] = analysis.warnings;
  j["study"] = study.resolved;
  return analysis;
}

void WriteGsaAnalysis(const GsaAnalysis& analysis, const std::string& dir) {
  WriteFileAtomically(dir + "/indices.csv", analysis.indices_csv);
  WriteFileAtomically(dir + "/convergence.csv", analysis.convergence_csv);
  if (!analysis.indices2_csv.empty()) WriteFileAtomically(dir + "/indices2.csv", analysis.indices2_csv);
  WriteFileAtomically(dir + "/indices.json", analysis.indices_json.dump(2) + "\n");
}

GsaAnalysis AnalyzeGsaDirectory(const GsaStudy& study, const std::string& dir, const std::string& out_dir, int threads,
                                const std::string& famvr_version) {
  const std::string path = dir + "/results.csv";
  const DesignTable table = ReadDesignCsv(path, /*allow_nonfinite=*/true);
  GsaAnalysis analysis = AnalyzeGsaTable(study, table, path, threads, famvr_version);
  WriteGsaAnalysis(analysis, out_dir);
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
    EnsureDirectory(options.out_dir);
    WriteFileAtomically(options.out_dir + "/study.json", study.resolved.dump(2) + "\n");
  });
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
  WriteFileAtomicallyWith(design_csv, [&](std::ostream& design) {
    WriteFileAtomicallyWith(results_csv, [&](std::ostream& out) { WriteFlatCsvs(design, x, &out, &y, threads); });
  });
  WriteFileAtomicallyWith(options.out_dir + "/results.json",
                          [&](std::ostream& out) { WriteFlatResultsJson(out, t, x, y, threads); });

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
  WriteGsaAnalysis(summary.analysis, options.out_dir);
  summary.analyzed = true;
  return summary;
}

}  // namespace

GsaRunSummary RunGsa(const GsaStudy& study, const GsaRunOptions& options) {
  if (options.out_dir.empty()) throw InputError("gsa: an output folder is required (--out DIR)");
  const GsaSettings& s = study.gsa;
  const UnitDesign unit = GsaUnitDesign(study);
  if (s.model != GsaModel::kSimulation) return RunTestFunctionGsa(study, options, unit);
  std::vector<std::vector<json>> values = GsaDesignValues(study, unit);
  const std::vector<std::string> factor_fields = s.factors.columns();  // a group: one column per coordinate
  GsaRunSummary summary;
  summary.design_rows = values.size();
  MpiSession::OnRoot([&] {
    EnsureDirectory(options.out_dir);
    WriteFileAtomically(options.out_dir + "/study.json", study.resolved.dump(2) + "\n");
    WriteFileAtomically(options.out_dir + "/design.csv", DesignCsv({factor_fields, values}));
  });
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
    return SimulationOutputs(Simulate(GsaDesignRowConfig(run, study.gsa.factors, v.data() + offset, where)));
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
  WriteGsaAnalysis(summary.analysis, options.out_dir);
  summary.analyzed = true;
  return summary;
}

}  // namespace famvr
