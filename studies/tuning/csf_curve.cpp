#include "studies/tuning/csf_curve.h"

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "base/input_error.h"
#include "studies/common/progress.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {
/// The smallest tolerance of the c_SF bisection, relative to c_SF_upper.
constexpr double kMinRelativeCsfTolerance = 1e-9;
}  // namespace

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Bisection state of one s_eps.
struct Bracket {
  double lo = kNaN;  ///< chatters
  double hi = kNaN;  ///< chatter-free
  bool resolved = false;
};

}  // namespace

const std::vector<std::string>& CsfCurveVariables() {
  static const std::vector<std::string> kVariables = {"c_SF", "hysteresis", "min_dwell_s"};
  return kVariables;
}

CsfCurveOptions ParseCsfStudy(const nlohmann::json& resolved_study, const std::string& file) {
  const FieldReader top(resolved_study, file);
  if (top.Has("runs"))
    top.Fail("runs", "a tune-csf study has no runs (list its trajectories in tune_csf.trajectories)");
  if (!top.Has("tune_csf") && top.Has("tune")) {
    top.Fail("tune", "this is a study for famvr tune; famvr tune-csf needs a \"tune_csf\" object");
  }
  if (!top.Has("tune_csf")) top.Fail("tune_csf", "missing: a tune-csf study needs a \"tune_csf\" object");
  const FieldReader t = top.Object("tune_csf");
  t.RejectUnknownKeys(
      {"description", "s_eps", "variable", "lower", "upper", "c_SF_lower", "c_SF_upper", "tolerance", "trajectories"});
  nlohmann::json study = resolved_study;
  study.erase("tune_csf");
  const SimulationConfig base = ParseSimulationConfig(study, file);
  if (base.controller_model.uncorrected) {
    top.Fail("controller.scenario", "the uncorrected controller (ideal model E11) has no free-strain fit to scale");
  }

  CsfCurveOptions o;
  o.where = file;
  o.s_eps = t.NumberArray("s_eps");
  if (o.s_eps.empty()) t.Fail("s_eps", "expected a non-empty array of positive numbers, got []");
  for (size_t i = 0; i < o.s_eps.size(); ++i) {
    if (!(o.s_eps[i] > 0.0))
      t.Fail("s_eps", "s_eps[" + std::to_string(i) + "] must be > 0, got " + std::to_string(o.s_eps[i]));
  }
  if (t.Has("variable")) {
    o.variable = t.String("variable");
    bool known = false;
    for (const std::string& v : CsfCurveVariables()) known = known || v == o.variable;
    if (!known) t.Fail("variable", "unknown variable \"" + o.variable + "\" (known: c_SF, hysteresis, min_dwell_s)");
  }
  o.field = "controller." + o.variable;
  const bool is_c_SF = o.variable == "c_SF";
  for (const char* key : {"lower", "upper"}) {
    if (t.Has(std::string("c_SF_") + key) && !is_c_SF) {
      t.Fail(std::string("c_SF_") + key, "the variable is " + o.variable + ": give its range as \"lower\", \"upper\"");
    }
    if (t.Has(std::string("c_SF_") + key) && t.Has(key)) {
      t.Fail(key, std::string("give either c_SF_") + key + " or " + key + ", not both");
    }
  }
  const std::string lower_key = t.Has("lower") || !is_c_SF ? "lower" : "c_SF_lower";
  const std::string upper_key = t.Has("upper") || !is_c_SF ? "upper" : "c_SF_upper";
  if (is_c_SF) {
    if (t.Has(lower_key)) o.c_SF_lower = t.PositiveNumber(lower_key);
    if (t.Has(upper_key)) o.c_SF_upper = t.PositiveNumber(upper_key);
  } else {
    // Section 12: 0 <= h < 1, t_d >= 0; defaults [0, 0.5] (h) and [0, 0.5] s (t_d).
    o.c_SF_lower = t.Has(lower_key) ? t.NonNegativeNumber(lower_key) : 0.0;
    o.c_SF_upper = t.Has(upper_key) ? t.NonNegativeNumber(upper_key) : 0.5;
    if (o.variable == "hysteresis" && !(o.c_SF_upper < 1.0)) {
      t.Fail(upper_key, "the hysteresis band is a fraction of F_max below 1, got " + JsonValueText(t.Get(upper_key)));
    }
  }
  if (!(o.c_SF_lower < o.c_SF_upper)) {
    std::ostringstream m;
    m << "must be above " << lower_key << " = " << o.c_SF_lower << " (range reversed or empty), got " << o.c_SF_upper;
    t.Fail(upper_key, m.str());
  }
  if (t.Has("c_SF_upper")) t.NumberIn("c_SF_upper", ranges::kModelScale);
  if (t.Has("tolerance")) o.tolerance = t.PositiveNumber("tolerance");
  // A bisection step must still change c_SF: far above the double spacing at c_SF_upper (issue 13).
  const double min_tolerance = kMinRelativeCsfTolerance * o.c_SF_upper;
  if (!(o.tolerance >= min_tolerance)) {
    std::ostringstream m;
    m << "must be >= " << min_tolerance << " (1e-9 of c_SF_upper; below that bisection cannot resolve c_SF), got "
      << JsonValueText(t.Get("tolerance"));
    t.Fail("tolerance", m.str());
  }
  if (!(o.tolerance < o.c_SF_upper - o.c_SF_lower)) {
    t.Fail("tolerance",
           "must be below " + upper_key + " - " + lower_key + " = " + std::to_string(o.c_SF_upper - o.c_SF_lower));
  }
  if (!t.Has("trajectories")) t.Fail("trajectories", "missing: the trajectories that must not chatter (a space)");
  o.set = ParseTrajectorySet(t.Get("trajectories"), study, file, t.FieldPath("trajectories"),
                             {"controller.s_eps", o.field});
  const std::vector<SimulationConfig> members = SetConfigs(o.set, {}, {});
  for (size_t i = 0; i < members.size(); ++i) {
    if (members[i].controller_model.uncorrected) {
      t.Fail("trajectories",
             "member " + std::to_string(i + 1) + " uses the uncorrected controller (no s_eps to scale)");
    }
  }
  return o;
}

CsfCurveSummary ComputeCsfCurve(const CsfCurveOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const size_t n = options.s_eps.size();
  CsfCurveSummary summary;
  summary.variable = options.variable;
  summary.points.resize(n);
  std::vector<Bracket> brackets(n);
  const int bisection_steps =
      static_cast<int>(std::ceil(std::log2((options.c_SF_upper - options.c_SF_lower) / options.tolerance)));
  ProgressReporter progress(
      n * options.set.size() * static_cast<size_t>(2 + std::max(0, bisection_steps)),
      {.label = "tune-csf", .unit = "simulations", .terminal = options.progress_terminal, .enabled = options.progress},
      std::cerr);

  // One round: the set at (s_eps[i], c[i]) for every listed i, in one parallel call.
  const auto round = [&](const std::vector<std::pair<size_t, double>>& jobs) {
    std::vector<SimulationConfig> configs;
    for (const auto& [i, c] : jobs) {
      std::vector<SimulationConfig> member =
          SetConfigs(options.set, {"controller.s_eps", options.field}, {options.s_eps[i], c});
      configs.insert(configs.end(), member.begin(), member.end());
    }
    const std::vector<SimulationResult> results = SimulateAll(configs, options.threads, /*across_ranks=*/true);
    progress.Advance(results.size());
    summary.simulations += static_cast<long>(results.size());
    ++summary.rounds;
    std::vector<SetMetrics> metrics;
    const size_t m = options.set.size();
    for (size_t j = 0; j < jobs.size(); ++j) {
      metrics.push_back(SummarizeSet({results.begin() + j * m, results.begin() + (j + 1) * m}));
      ++summary.points[jobs[j].first].evaluations;
    }
    return metrics;
  };

  // Both ends of the range.
  std::vector<std::pair<size_t, double>> jobs;
  for (size_t i = 0; i < n; ++i) {
    summary.points[i].s_eps = options.s_eps[i];
    jobs.push_back({i, options.c_SF_lower});
    jobs.push_back({i, options.c_SF_upper});
  }
  std::vector<SetMetrics> metrics = round(jobs);
  std::vector<SetMetrics> at_hi(n);
  for (size_t i = 0; i < n; ++i) {
    const SetMetrics& lower = metrics[2 * i];
    const SetMetrics& upper = metrics[2 * i + 1];
    CsfPoint& p = summary.points[i];
    if (lower.chatter_count == 0) {
      brackets[i] = {kNaN, options.c_SF_lower, true};
      at_hi[i] = lower;
    } else if (upper.chatter_count > 0) {
      brackets[i] = {options.c_SF_upper, kNaN, true};  // even the top of the range chatters
      p.at_required = upper;
    } else {
      brackets[i] = {options.c_SF_lower, options.c_SF_upper, false};
      at_hi[i] = upper;
    }
  }
  // Bisection in lockstep.
  while (true) {
    jobs.clear();
    for (size_t i = 0; i < n; ++i) {
      Bracket& b = brackets[i];
      const double mid = 0.5 * (b.lo + b.hi);
      // Terminates: the gap halves each round, and a midpoint equal to an end (double spacing) stops it.
      if (!b.resolved && (b.hi - b.lo <= options.tolerance || !(mid > b.lo && mid < b.hi))) b.resolved = true;
      if (!b.resolved) jobs.push_back({i, mid});
    }
    if (jobs.empty()) break;
    metrics = round(jobs);
    for (size_t j = 0; j < jobs.size(); ++j) {
      const auto [i, c] = jobs[j];
      if (metrics[j].chatter_count > 0) {
        brackets[i].lo = c;
      } else {
        brackets[i].hi = c;
        at_hi[i] = metrics[j];
      }
    }
  }
  progress.Finish();
  for (size_t i = 0; i < n; ++i) {
    CsfPoint& p = summary.points[i];
    p.chatter_free_in_range = !std::isnan(brackets[i].hi);
    p.required_c_SF = brackets[i].hi;
    p.chattering_below = brackets[i].lo;
    if (p.chatter_free_in_range) p.at_required = at_hi[i];
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

std::string CsfCurveSummary::BriefReport() const {
  std::ostringstream s;
  int none = 0;
  s << "tune-csf: " << points.size() << " s_eps values, required " << variable;
  for (const CsfPoint& p : points) {
    s << " " << p.s_eps << ":";
    if (p.chatter_free_in_range) {
      s << p.required_c_SF;
    } else {
      s << "none";
      ++none;
    }
  }
  s << "; " << none << " without a chatter-free " << variable << " in range; " << rounds << " rounds, " << simulations
    << " simulations in " << wall_s << " s";
  return s.str();
}

}  // namespace famvr
