#include "studies/gsa/gsa_estimates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>

#include "base/input_error.h"
#include "studies/gsa/gsa_study.h"
#include "studies/io/number_format.h"
#include "studies/sampling/morris_design.h"
#include "studies/sampling/saltelli_design.h"

namespace famvr {

namespace {

using nlohmann::json;

/// A results cell as a number: a boolean output (chatter) is 0 or 1, anything else NaN.
double EstimateCellNumber(const json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}

size_t EstimateColumnIndex(const std::vector<std::string>& columns, const std::string& name) {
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

/// Accepted and rejected `fit` draws of a Saltelli design: its 2N independent draws (the A and B
/// rows; AB_i repeat them), per fit factor; their warnings appended to `warnings`.
std::vector<GsaFitDraws> FitDraws(const GsaStudy& study, std::vector<std::string>* warnings) {
  const GsaSettings& s = study.gsa;
  std::vector<GsaFitDraws> report;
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
    report.push_back({f.field, file, stats});
    std::string warning = stats.Warning(file);
    if (warning.rfind("warning: ", 0) == 0) warning.erase(0, 9);  // the CLI prefixes "famvr: warning: "
    if (!warning.empty()) warnings->push_back(warning);
  }
  return report;
}

/// "x", "x, y" ... for messages.
std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

/// Issue 29: the table's design columns (every column but "run" and the output / metric
/// columns) must be the study's factors, so a --study that does not fit the table is refused.
void CheckDesignColumns(const GsaStudy& study, const DesignTable& table, const std::string& where) {
  std::vector<std::string> known = GsaSimulationOutputs(/*resistive=*/true);
  known.insert(known.end(), {"steps", "y", "run"});
  const std::vector<std::string> factors = study.gsa.factors.columns();
  std::vector<std::string> extra, missing;
  bool any = false;
  for (const std::string& f : table.fields) {
    if (std::find(known.begin(), known.end(), f) != known.end()) continue;
    any = true;
    if (std::find(factors.begin(), factors.end(), f) == factors.end()) extra.push_back(f);
  }
  if (!any) return;  // outputs only (a table of another tool): nothing to check
  for (const std::string& f : factors) {
    if (std::find(table.fields.begin(), table.fields.end(), f) == table.fields.end()) missing.push_back(f);
  }
  if (extra.empty() && missing.empty()) return;
  throw InputError(where + ": the table's design columns are not the study's factors (" + study.file + ": " +
                   JoinNames(factors) + ")" + (extra.empty() ? "" : "; not factors of the study: " + JoinNames(extra)) +
                   (missing.empty() ? "" : "; missing: " + JoinNames(missing)));
}

/// Issue 29: a Saltelli table's rows must be the study's design in its order: the factor
/// values equal the regenerated design row by row, or (a design made elsewhere, e.g. by SALib)
/// every block has the structure A, AB_i (A with factor i from B), [BA_i,] B. A table whose
/// rows were reordered has neither and is refused, naming the first cell that breaks the order.
void CheckSaltelliRows(const GsaStudy& study, const DesignTable& table, const std::vector<size_t>& rows,
                       const std::vector<std::vector<json>>& design, const std::string& where, const std::string& run) {
  const GsaSettings& s = study.gsa;
  std::vector<size_t> columns;  // per unit column of the factors, its table column
  for (const std::string& name : s.factors.columns()) {
    const auto it = std::find(table.fields.begin(), table.fields.end(), name);
    if (it == table.fields.end()) return;  // no factor values: nothing to check
    columns.push_back(static_cast<size_t>(it - table.fields.begin()));
  }
  bool same = rows.size() == design.size();
  for (size_t k = 0; same && k < rows.size(); ++k) {
    for (size_t c = 0; same && c < columns.size(); ++c) same = table.rows[rows[k]][columns[c]] == design[k][c];
  }
  if (same) return;
  const size_t d = s.factors.size(), block = SaltelliBlockSize(d, s.second_order);
  for (size_t k = 0; k < rows.size(); ++k) {
    const size_t in_block = k % block, first = k - in_block;
    if (in_block == 0 || in_block == block - 1) continue;  // A, B
    const bool ab = in_block <= d;                         // AB_i, else BA_i
    const Factor& f = s.factors.factors[(in_block - 1) % d];
    for (size_t c = 0; c < columns.size(); ++c) {
      const int unit_column = static_cast<int>(c);
      const bool moved = unit_column >= f.first_column && unit_column < f.first_column + f.distribution.dimension;
      const size_t from = (moved == ab) ? first + block - 1 : first;  // B's row or A's row
      const json& value = table.rows[rows[k]][columns[c]];
      if (value == table.rows[rows[from]][columns[c]]) continue;
      throw InputError(table.Where(where, rows[k]) + ", column \"" + table.fields[columns[c]] + "\": " + value.dump() +
                       " is neither the study's design value (" + study.file + ", seed " + std::to_string(s.seed) +
                       ") nor " + (from == first ? "A's" : "B's") + " value " +
                       table.rows[rows[from]][columns[c]].dump() + " of its block (" + (ab ? "AB_" : "BA_") +
                       std::to_string((in_block - 1) % d + 1) + (run.empty() ? "" : ", run " + run) +
                       "): the rows are not a Saltelli design in SALib's order (reordered or another design?)");
    }
  }
}

}  // namespace

GsaEstimates EstimateGsa(const GsaStudy& study, const DesignTable& table, const std::string& where, int threads) {
  const GsaSettings& s = study.gsa;
  const size_t d = s.factors.size();
  const bool sobol = s.method == GsaMethod::kSobol;
  const bool second_order = sobol && s.second_order;

  // Group the rows by run.
  std::vector<RunRows> groups;
  const size_t run_column = EstimateColumnIndex(table.fields, "run");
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
    const size_t c = EstimateColumnIndex(table.fields, out);
    if (c == SIZE_MAX) throw InputError(where + ": no column \"" + out + "\" (an output of the study)");
    output_columns.push_back(c);
  }
  CheckDesignColumns(study, table, where);
  GsaEstimates e;
  e.method = s.method;
  e.second_order = second_order;
  e.named_runs = study.named_runs;
  e.results = where;
  e.factors = s.factors.fields();
  std::vector<size_t> factor_columns;
  if (!sobol) {
    for (const std::string& f : e.factors) {
      const size_t c = EstimateColumnIndex(table.fields, f);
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
  for (const RunRows& g : groups) e.runs.push_back(g.name);
  bool has_factor_columns = true;
  for (const std::string& name : s.factors.columns()) {
    has_factor_columns = has_factor_columns && EstimateColumnIndex(table.fields, name) != SIZE_MAX;
  }
  if (sobol && has_factor_columns) {
    const std::vector<std::vector<json>> design = GsaDesignValues(study, GsaUnitDesign(study));
    for (const RunRows& g : groups) CheckSaltelliRows(study, table, g.rows, design, where, g.name);
  }
  e.rows_per_run = groups.front().rows.size();

  // Morris moves: exact from the study's own design when the table holds it, else from the values.
  std::optional<std::vector<MorrisStep>> own_steps;
  std::vector<std::vector<json>> own_values;
  if (!sobol) {
    const UnitDesign unit = GsaUnitDesign(study);
    own_values = GsaDesignValues(study, unit);
    own_steps = MorrisStepsFromUnitDesign(unit, s.factors);
  }

  // X17: per run, the chatter flag of each A row (-1: not finite).
  std::vector<std::pair<std::string, std::vector<int>>> chatter_flags;
  for (const RunRows& g : groups) {
    const size_t units = g.rows.size() / block;  // N or r
    e.design_size = units;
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
      GsaOutputEstimates out;
      out.run = g.name;
      out.output = s.outputs[o];
      out.rows = g.rows.size();
      std::vector<double> y;
      y.reserve(g.rows.size());
      for (size_t r : g.rows) {
        const json& cell = table.rows[r][output_columns[o]];
        if (!cell.is_number() && !cell.is_boolean()) {
          throw InputError(table.Where(where, r) + ", column \"" + out.output + "\": expected a number, got " +
                           cell.dump());
        }
        y.push_back(EstimateCellNumber(cell));
        if (!std::isfinite(y.back())) ++out.nonfinite;
      }
      if (out.nonfinite > 0) {
        e.warnings.push_back(out.output + (g.name.empty() ? "" : " [" + g.name + "]") + ": " +
                             std::to_string(out.nonfinite) + " of " + std::to_string(y.size()) +
                             " runs are not finite (efficiency without supply energy?); its indices are NaN");
      }
      // A constant output (every usable row the same value) has no index: V = 0 (X13, X14).
      if (out.nonfinite == 0) {
        const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
        out.constant = !y.empty() && *lo == *hi;
      }
      if (out.constant) {
        e.warnings.push_back(out.output + (g.name.empty() ? "" : " [" + g.name + "]") +
                             ": constant output, no index (every run gives " + FormatNumber(y.front()) + ")");
      } else if (sobol) {
        // X13, X14 (and the S_ik of section 15) with their bootstrap intervals: sobol_indices.h.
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
          SobolEstimates all = EstimateSobol(split, options);
          if (!all.second.empty()) out.second = std::move(all.second);
          out.convergence.push_back({n, std::move(all.first), {}});
        }
      } else {
        // X15: mu, mu*, sigma of the elementary effects with the bootstrap interval of mu*.
        for (size_t r : ConvergenceSizes(units)) {
          MorrisOptions options;
          options.delta = MorrisDelta(s.levels);
          options.trajectories = r;
          options.resamples = s.bootstrap;
          options.seed = s.seed;
          out.convergence.push_back({r, {}, EstimateMorrisIndices(y, steps, d, options)});
        }
      }
      // X17: the A rows' chatter flags of this run (the draws), counted over runs below.
      if (sobol && out.output == "chatter") {
        std::vector<int> flags(units, -1);
        for (size_t j = 0; j < units; ++j) {
          const double v = y[j * block];
          if (std::isfinite(v)) flags[j] = v > 0.5 ? 1 : 0;
        }
        chatter_flags.emplace_back(g.name, std::move(flags));
      }
      e.outputs.push_back(std::move(out));
    }
  }
  // X17: per run its fraction of chattering draws; with several runs a draw chatters when any
  // run chatters on it (a draw whose flag is not finite in some run is not counted).
  const auto add_chatter = [&](const std::string& label, const std::vector<size_t>& members) {
    GsaChatter c;
    c.run = label;
    long chattering = 0, draws = 0;
    const size_t n = chatter_flags.front().second.size();
    for (size_t j = 0; j < n; ++j) {
      bool usable = true, any = false;
      for (size_t m : members) {
        const int flag = chatter_flags[m].second[j];
        usable = usable && flag >= 0;
        any = any || flag == 1;
      }
      if (!usable) continue;
      ++draws;
      if (any) ++chattering;
    }
    for (size_t m : members) c.runs.push_back(chatter_flags[m].first);
    c.wilson = WilsonInterval(chattering, draws);
    ClopperPearsonInterval(chattering, draws, 0.05, &c.clopper_pearson_low, &c.clopper_pearson_high);
    e.chatter.push_back(std::move(c));
  };
  std::vector<size_t> every;
  for (size_t m = 0; m < chatter_flags.size(); ++m) {
    add_chatter(chatter_flags[m].first, {m});
    every.push_back(m);
  }
  if (chatter_flags.size() > 1) add_chatter("any", every);
  e.fit_draws = FitDraws(study, &e.warnings);
  return e;
}

}  // namespace famvr
