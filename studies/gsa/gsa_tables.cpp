#include "studies/gsa/gsa_tables.h"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace famvr {

namespace {

/// The leading text columns: [run,] output and the factor column(s).
std::vector<GsaColumn> KeyColumns(bool with_run, std::initializer_list<const char*> factor_columns) {
  std::vector<GsaColumn> columns;
  if (with_run) columns.push_back({"run", "", GsaCellKind::kText});
  columns.push_back({"output", "", GsaCellKind::kText});
  for (const char* name : factor_columns) columns.push_back({name, "", GsaCellKind::kText});
  return columns;
}

/// The value columns of indices.csv: Sobol' S1, ST (X13, X14) and their intervals, or Morris'
/// mu, mu*, sigma (X15) and the interval of mu*.
std::vector<GsaColumn> ValueColumns(bool sobol) {
  if (sobol) {
    return {{"S1", "1", GsaCellKind::kNumber},      {"S1_low", "1", GsaCellKind::kNumber},
            {"S1_high", "1", GsaCellKind::kNumber}, {"S1_conf", "1", GsaCellKind::kNumber},
            {"ST", "1", GsaCellKind::kNumber},      {"ST_low", "1", GsaCellKind::kNumber},
            {"ST_high", "1", GsaCellKind::kNumber}, {"ST_conf", "1", GsaCellKind::kNumber}};
  }
  return {{"mu", "output", GsaCellKind::kNumber},           {"mu_star", "output", GsaCellKind::kNumber},
          {"sigma", "output", GsaCellKind::kNumber},        {"mu_star_low", "output", GsaCellKind::kNumber},
          {"mu_star_high", "output", GsaCellKind::kNumber}, {"mu_star_conf", "output", GsaCellKind::kNumber}};
}

/// One factor's values at one size, in ValueColumns order.
void AppendValues(const GsaEstimates& e, const GsaSizeEstimates& at, size_t i, std::vector<GsaCell>* cells) {
  if (e.sobol()) {
    const SobolIndex& x = at.sobol[i];
    cells->insert(cells->end(), {x.S1, x.S1_low, x.S1_high, x.S1_conf, x.ST, x.ST_low, x.ST_high, x.ST_conf});
  } else {
    const MorrisIndex& x = at.morris[i];
    cells->insert(cells->end(), {x.mu, x.mu_star, x.sigma, x.mu_star_low, x.mu_star_high, x.mu_star_conf});
  }
}

}  // namespace

size_t GsaTable::column(const std::string& name) const {
  const auto it = std::find_if(columns.begin(), columns.end(), [&](const GsaColumn& c) { return c.name == name; });
  return it == columns.end() ? SIZE_MAX : static_cast<size_t>(it - columns.begin());
}

GsaTables GsaIndexTables(const GsaEstimates& e) {
  const bool with_run = e.named_runs;
  GsaTables t;
  t.indices.columns = KeyColumns(with_run, {"factor"});
  t.convergence.columns = t.indices.columns;
  t.convergence.columns.push_back({e.sobol() ? "N" : "trajectories", "1", GsaCellKind::kInteger});
  for (const GsaColumn& c : ValueColumns(e.sobol())) {
    t.indices.columns.push_back(c);
    t.convergence.columns.push_back(c);
  }
  if (e.second_order) {
    t.indices2.emplace();
    t.indices2->columns = KeyColumns(with_run, {"factor_i", "factor_j"});
    t.indices2->columns.insert(t.indices2->columns.end(), {{"S2", "1", GsaCellKind::kNumber},
                                                           {"S2_low", "1", GsaCellKind::kNumber},
                                                           {"S2_high", "1", GsaCellKind::kNumber},
                                                           {"S2_conf", "1", GsaCellKind::kNumber}});
  }
  for (const GsaOutputEstimates& o : e.outputs) {
    const auto key = [&](std::initializer_list<std::string> factors) {
      std::vector<GsaCell> cells;
      if (with_run) cells.emplace_back(o.run);
      cells.emplace_back(o.output);
      for (const std::string& f : factors) cells.emplace_back(f);
      return cells;
    };
    for (const GsaSizeEstimates& at : o.convergence) {
      for (size_t i = 0; i < e.factors.size(); ++i) {
        std::vector<GsaCell> cells = key({e.factors[i]});
        if (at.size == e.design_size) {
          std::vector<GsaCell> full = cells;
          AppendValues(e, at, i, &full);
          t.indices.rows.push_back(std::move(full));
        }
        cells.emplace_back(static_cast<std::int64_t>(at.size));
        AppendValues(e, at, i, &cells);
        t.convergence.rows.push_back(std::move(cells));
      }
    }
    if (t.indices2) {
      for (const SobolIndex2& x : o.second) {
        std::vector<GsaCell> cells = key({e.factors[x.i], e.factors[x.k]});
        cells.insert(cells.end(), {x.S2, x.S2_low, x.S2_high, x.S2_conf});
        t.indices2->rows.push_back(std::move(cells));
      }
    }
  }
  return t;
}

}  // namespace famvr
