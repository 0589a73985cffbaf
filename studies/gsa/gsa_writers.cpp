#include "studies/gsa/gsa_writers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "base/csv.h"
#include "studies/io/json_number.h"
#include "studies/io/number_format.h"
#include "studies/sampling/morris_design.h"
#include "studies/sampling/saltelli_design.h"

namespace famvr {

namespace {

using nlohmann::json;

/// "x [lo, hi]" with 3 significant digits, for the console.
std::string Interval(double x, double lo, double hi) {
  char text[96];
  std::snprintf(text, sizeof text, "%.3g [%.3g, %.3g]", x, lo, hi);
  return text;
}

/// "[lo, hi]" with 3 significant digits.
std::string Bracket(double lo, double hi) {
  char text[64];
  std::snprintf(text, sizeof text, "[%.3g, %.3g]", lo, hi);
  return text;
}

std::string CellText(const GsaCell& cell) {
  switch (cell.index()) {
    case 0:
      return FormatNumber(std::get<double>(cell));
    case 1:
      return std::to_string(std::get<std::int64_t>(cell));
    default:
      return CsvCell(std::get<std::string>(cell));  // the one quoting rule (base/csv.h)
  }
}

/// The label of an output in the console: "IAE_rad_s" or "IAE_rad_s [batch]".
std::string OutputLabel(const GsaOutputEstimates& o) { return o.output + (o.run.empty() ? "" : " [" + o.run + "]"); }

}  // namespace

std::string GsaTableCsv(const GsaTable& table) {
  std::string text;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (c) text += ',';
    text += CsvCell(table.columns[c].name);
  }
  text += "\n";
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::vector<GsaCell>& row = table.rows[r];
    if (row.size() != table.columns.size()) {
      throw std::logic_error("gsa table: row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                             " cells for " + std::to_string(table.columns.size()) + " columns");
    }
    for (size_t c = 0; c < row.size(); ++c) {
      if (row[c].index() != static_cast<size_t>(table.columns[c].kind)) {
        throw std::logic_error("gsa table: row " + std::to_string(r) + ", column " + table.columns[c].name +
                               ": the cell is not of the column's kind");
      }
      if (c) text += ',';
      text += CellText(row[c]);
    }
    text += "\n";
  }
  return text;
}

json GsaIndicesJson(const GsaStudy& study, const GsaEstimates& e, const std::string& famvr_version) {
  const GsaSettings& s = study.gsa;
  const bool sobol = e.sobol();
  const bool with_run = e.named_runs;
  json indices = json::array(), convergence = json::array(), chatter = json::array(), indices2 = json::array();
  for (const GsaOutputEstimates& o : e.outputs) {
    const auto entry = [&](const std::string& factor) {
      json x;
      if (with_run) x["run"] = o.run;
      x["output"] = o.output;
      x["factor"] = factor;
      return x;
    };
    // One factor's estimates at one size: an entry of "convergence" and at the full size
    // also of "indices" (without the size).
    const auto add = [&](const std::string& factor, const char* size_key, size_t size,
                         std::initializer_list<std::pair<const char*, double>> named) {
      json c = entry(factor);
      c[size_key] = size;
      for (const auto& [key, value] : named) c[key] = NumberOrNull<json>(value);
      convergence.push_back(c);
      if (size == e.design_size) {
        c.erase(size_key);
        indices.push_back(c);
      }
    };
    for (const GsaSizeEstimates& at : o.convergence) {
      for (size_t i = 0; i < e.factors.size(); ++i) {
        if (sobol) {
          const SobolIndex& x = at.sobol[i];
          add(e.factors[i], "N", at.size,
              {{"S1", x.S1},
               {"S1_low", x.S1_low},
               {"S1_high", x.S1_high},
               {"S1_conf", x.S1_conf},
               {"ST", x.ST},
               {"ST_low", x.ST_low},
               {"ST_high", x.ST_high},
               {"ST_conf", x.ST_conf}});
        } else {
          const MorrisIndex& x = at.morris[i];
          add(e.factors[i], "trajectories", at.size,
              {{"mu", x.mu},
               {"mu_star", x.mu_star},
               {"sigma", x.sigma},
               {"mu_star_low", x.mu_star_low},
               {"mu_star_high", x.mu_star_high},
               {"mu_star_conf", x.mu_star_conf}});
        }
      }
    }
    for (const SobolIndex2& x : o.second) {
      json x2;
      if (with_run) x2["run"] = o.run;
      x2["output"] = o.output;
      x2["factor_i"] = e.factors[x.i];
      x2["factor_j"] = e.factors[x.k];
      x2["S2"] = NumberOrNull<json>(x.S2);
      x2["S2_low"] = NumberOrNull<json>(x.S2_low);
      x2["S2_high"] = NumberOrNull<json>(x.S2_high);
      x2["S2_conf"] = NumberOrNull<json>(x.S2_conf);
      indices2.push_back(x2);
    }
  }
  // X17: draws are the N rows of A (the only sample of the inputs in a Saltelli design).
  for (const GsaChatter& x : e.chatter) {
    const ProportionInterval& p = x.wilson;
    json c;
    if (with_run) {
      c["run"] = x.run;
      c["runs_counted"] = x.runs;
    }
    c["probability"] = NumberOrNull<json>(p.p);
    c["wilson_low"] = NumberOrNull<json>(p.low);
    c["wilson_high"] = NumberOrNull<json>(p.high);
    c["clopper_pearson_low"] = NumberOrNull<json>(x.clopper_pearson_low);
    c["clopper_pearson_high"] = NumberOrNull<json>(x.clopper_pearson_high);
    c["chattering_draws"] = p.successes;
    c["draws"] = p.trials;
    c["sample"] = x.runs.size() > 1 ? "the N rows of A; a draw chatters when any of the runs chatters on it"
                                    : "the N rows of A (B and AB_i are no further sample of the inputs)";
    chatter.push_back(c);
  }
  json fit_draws = json::array();
  for (const GsaFitDraws& f : e.fit_draws) {
    fit_draws.push_back({{"factor", f.factor},
                         {"fit_file", f.fit_file},
                         {"draws", f.stats.accepted},
                         {"rejected", f.stats.rejected},
                         {"rejection_rate", f.stats.rejection_rate()},
                         {"redraw", "deterministic, seeded by the draw's own unit coordinates"}});
  }

  json j;
  j["famvr_version"] = famvr_version;
  j["study_file"] = study.file;
  j["results"] = e.results;
  j["method"] = sobol ? "sobol" : "morris";
  if (sobol) {
    j["N"] = s.N;
    j["design"] = BaseSamplerName(s.design);
    j["estimators"] = {{"S1", "Saltelli et al. 2010 (docs/model.md X13)"}, {"ST", "Jansen 1999 (X14)"}};
    j["second_order"] = e.second_order;
    if (e.second_order) {
      j["estimators"]["S2"] = "Saltelli 2002 as SALib's calc_second_order (docs/model.md section 15)";
    }
  } else {
    j["trajectories"] = s.trajectories;
    j["levels"] = s.levels;
    j["delta"] = MorrisDelta(s.levels);
  }
  j["rows_per_run"] = e.rows_per_run;
  j["seed"] = s.seed;
  j["bootstrap_resamples"] = s.bootstrap;
  j["confidence"] = 0.95;
  j["model"] = s.model == GsaModel::kSimulation ? json("simulation")
               : s.model == GsaModel::kIshigami ? json("ishigami")
                                                : json({{"sobol_g", s.g_a}});
  j["factors"] = s.factors.Spec();
  j["outputs"] = s.outputs;
  if (with_run) j["runs"] = e.runs;
  j["indices"] = indices;
  j["convergence"] = convergence;
  if (e.second_order) j["indices2"] = indices2;
  if (!chatter.empty()) j["chatter_probability"] = chatter;
  if (!fit_draws.empty()) j["fit_draws"] = fit_draws;
  j["warnings"] = e.warnings;
  j["study"] = study.resolved;
  return j;
}

std::string GsaSummaryText(const GsaEstimates& e) {
  std::string text;
  const std::vector<std::string>& names = e.factors;
  for (const GsaOutputEstimates& o : e.outputs) {
    const std::string label = OutputLabel(o);
    for (const GsaSizeEstimates& at : o.convergence) {
      if (at.size != e.design_size) continue;
      size_t best = 0;
      if (e.sobol()) {
        const std::vector<SobolIndex>& est = at.sobol;
        for (size_t i = 1; i < est.size(); ++i) {
          if (est[i].ST > est[best].ST || !std::isfinite(est[best].ST)) best = i;
        }
        text += "famvr: gsa: " + label + ": largest ST " + names[best] + " " +
                Interval(est[best].ST, est[best].ST_low, est[best].ST_high) + ", its S1 " +
                Interval(est[best].S1, est[best].S1_low, est[best].S1_high) + "\n";
      } else {
        const std::vector<MorrisIndex>& est = at.morris;
        for (size_t i = 1; i < est.size(); ++i) {
          if (est[i].mu_star > est[best].mu_star) best = i;
        }
        text += "famvr: gsa: " + label + ": largest mu* " + names[best] + " " +
                Interval(est[best].mu_star, est[best].mu_star_low, est[best].mu_star_high) + ", sigma " +
                FormatNumber(est[best].sigma) + "\n";
      }
    }
    if (!o.second.empty()) {
      const auto top = std::max_element(o.second.begin(), o.second.end(), [](const auto& a, const auto& b) {
        return !(a.S2 >= b.S2);  // a NaN is never the largest
      });
      text += "famvr: gsa: " + label + ": largest S2 " + names[top->i] + " x " + names[top->k] + " " +
              Interval(top->S2, top->S2_low, top->S2_high) + "\n";
    }
  }
  for (const GsaChatter& x : e.chatter) {
    const ProportionInterval& p = x.wilson;
    text += "famvr: gsa: chatter probability" + (x.run.empty() ? "" : " [" + x.run + "]") + ": " +
            Interval(p.p, p.low, p.high) + " (Wilson 95 %; Clopper-Pearson " +
            Bracket(x.clopper_pearson_low, x.clopper_pearson_high) + "; " + std::to_string(p.successes) + " of " +
            std::to_string(p.trials) + " draws, the rows of A)\n";
  }
  for (const GsaFitDraws& f : e.fit_draws) {
    text += "famvr: gsa: fit " + f.factor + " (" + f.fit_file + "): " + std::to_string(f.stats.rejected) +
            " rejected draws for " + std::to_string(f.stats.accepted) + " accepted (rejection rate " +
            FormatNumber(f.stats.rejection_rate()) + ")\n";
  }
  return text;
}

std::string GsaConsoleReport(const GsaEstimates& e, const std::string& dir) {
  std::string text;
  for (const std::string& w : e.warnings) text += "famvr: warning: " + w + "\n";
  return text + GsaSummaryText(e) + "famvr: gsa: wrote " + dir + "/indices.csv, " + dir + "/convergence.csv" +
         (e.second_order ? ", " + dir + "/indices2.csv" : std::string()) + " and " + dir + "/indices.json\n";
}

}  // namespace famvr
