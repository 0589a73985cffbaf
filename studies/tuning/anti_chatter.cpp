#include "studies/tuning/anti_chatter.h"

#include <chrono>
#include <cmath>
#include <iostream>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"

namespace famvr {

namespace {

/// The study with the scheme set, ready for a tune_csf object.
nlohmann::json StudyForScheme(const nlohmann::json& base, const std::string& scheme) {
  nlohmann::json study = base;
  study["scheme"] = scheme;
  return study;
}

}  // namespace

AntiChatterOptions ParseAntiChatterStudy(const nlohmann::json& resolved_study, const std::string& file) {
  const FieldReader top(resolved_study, file);
  if (top.Has("runs")) top.Fail("runs", "an anti-chatter study has no runs (its trajectories are sets)");
  if (!top.Has("anti_chatter"))
    top.Fail("anti_chatter", "missing: an anti-chatter study needs an \"anti_chatter\" object");
  const FieldReader a = top.Object("anti_chatter");
  a.RejectUnknownKeys({"s_eps", "schemes", "rules", "design_set", "evaluation_set", "evaluation_labels"});
  AntiChatterOptions o;
  o.where = file;
  o.study = resolved_study;
  o.study.erase("anti_chatter");
  ParseSimulationConfig(o.study, file);  // the base must be a valid study

  o.s_eps = a.NumberArray("s_eps");
  if (o.s_eps.empty()) a.Fail("s_eps", "expected a non-empty array of positive numbers, got []");
  for (double s : o.s_eps) {
    if (!(s > 0.0)) a.Fail("s_eps", "every s_eps must be > 0, got " + std::to_string(s));
  }
  const nlohmann::json& schemes = a.Get("schemes");
  if (!schemes.is_array() || schemes.empty()) a.Fail("schemes", "expected [\"batch\", \"orderly\"] or a part of it");
  for (const nlohmann::json& s : schemes) {
    if (!s.is_string() || (s != "batch" && s != "orderly")) {
      a.Fail("schemes", "the switching rules act on batch or orderly recruitment, got " + JsonValueText(s));
    }
    o.schemes.push_back(s.get<std::string>());
  }
  const nlohmann::json& rules = a.Get("rules");
  if (!rules.is_array() || rules.empty()) a.Fail("rules", "expected a non-empty array of rule objects");
  for (size_t i = 0; i < rules.size(); ++i) {
    const FieldReader r(rules[i], file, a.FieldPath("rules") + "[" + std::to_string(i) + "]");
    r.RejectUnknownKeys({"name", "variable", "lower", "upper", "tolerance", "fixed"});
    AntiChatterRule rule;
    rule.name = r.String("name");
    if (rule.name == "none") r.Fail("name", "\"none\" is the baseline's name");
    for (const AntiChatterRule& other : o.rules) {
      if (other.name == rule.name) r.Fail("name", "duplicate rule name \"" + rule.name + "\"");
    }
    rule.variable = r.String("variable");
    rule.lower = r.Number("lower");
    rule.upper = r.Number("upper");
    if (r.Has("tolerance")) rule.tolerance = r.PositiveNumber("tolerance");
    if (r.Has("fixed")) {
      const FieldReader fixed = r.Object("fixed");
      for (const auto& item : rules[i]["fixed"].items()) {
        if (item.key() == "controller." + rule.variable || item.key() == "controller.s_eps" || item.key() == "scheme") {
          fixed.Fail(item.key(), "is set by the comparison itself");
        }
        rule.fixed_fields.push_back(item.key());
        rule.fixed_values.push_back(item.value());
      }
    }
    o.rules.push_back(rule);
  }
  o.design_set = a.Get("design_set");
  o.evaluation_set = a.Get("evaluation_set");
  // Check the rules and both sets now, through the tune-csf parser (every field and range).
  for (const std::string& scheme : o.schemes) {
    for (const AntiChatterRule& rule : o.rules) {
      nlohmann::json study = StudyAtPoint(StudyForScheme(o.study, scheme), rule.fixed_fields, rule.fixed_values);
      study["tune_csf"] = {{"s_eps", o.s_eps},    {"variable", rule.variable},   {"lower", rule.lower},
                           {"upper", rule.upper}, {"tolerance", rule.tolerance}, {"trajectories", o.design_set}};
      try {
        ParseCsfStudy(study, file);
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (anti_chatter.rules[" + rule.name + "], scheme " + scheme + ")");
      }
    }
  }
  const TrajectorySet evaluation = ParseTrajectorySet(o.evaluation_set, o.study, file, a.FieldPath("evaluation_set"),
                                                      {"controller.s_eps", "scheme"});
  if (a.Has("evaluation_labels")) {
    const nlohmann::json& labels = a.Get("evaluation_labels");
    if (!labels.is_array() || labels.size() != evaluation.size()) {
      a.Fail("evaluation_labels",
             "expected one label per evaluation member (" + std::to_string(evaluation.size()) + ")");
    }
    for (const nlohmann::json& l : labels) {
      if (!l.is_string()) a.Fail("evaluation_labels", "expected strings, got " + JsonValueText(l));
      o.evaluation_labels.push_back(l.get<std::string>());
    }
  } else {
    for (size_t i = 0; i < evaluation.size(); ++i) o.evaluation_labels.push_back("member " + std::to_string(i + 1));
  }
  return o;
}

AntiChatterSummary RunAntiChatter(const AntiChatterOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  AntiChatterSummary summary;
  // 1. Design values: tune-csf's bisection per scheme x rule (s_eps in lockstep).
  std::vector<std::vector<CsfPoint>> design(o.schemes.size() * o.rules.size());
  for (size_t s = 0; s < o.schemes.size(); ++s) {
    for (size_t r = 0; r < o.rules.size(); ++r) {
      const AntiChatterRule& rule = o.rules[r];
      nlohmann::json study = StudyAtPoint(StudyForScheme(o.study, o.schemes[s]), rule.fixed_fields, rule.fixed_values);
      study["tune_csf"] = {{"s_eps", o.s_eps},    {"variable", rule.variable},   {"lower", rule.lower},
                           {"upper", rule.upper}, {"tolerance", rule.tolerance}, {"trajectories", o.design_set}};
      CsfCurveOptions curve_options = ParseCsfStudy(study, o.where);
      curve_options.threads = o.threads;
      curve_options.progress = o.progress;
      if (o.progress) std::cerr << "famvr: anti-chatter: design curve " << o.schemes[s] << " / " << rule.name << "\n";
      CsfCurveSummary curve = ComputeCsfCurve(curve_options);
      summary.simulations += curve.simulations;
      design[s * o.rules.size() + r] = curve.points;
      summary.curve_keys.push_back(o.schemes[s] + "/" + rule.name);
      summary.curves.push_back(std::move(curve));
    }
  }
  // 2. The evaluation set at every (s_eps, scheme, rule) design value, and the baseline, in one parallel call.
  struct Job {
    double s_eps;
    size_t scheme;
    int rule;  ///< -1: baseline
  };
  std::vector<Job> jobs;
  std::vector<SimulationConfig> configs;
  size_t members = 0;
  for (size_t i = 0; i < o.s_eps.size(); ++i) {
    for (size_t s = 0; s < o.schemes.size(); ++s) {
      const TrajectorySet set = ParseTrajectorySet(o.evaluation_set, StudyForScheme(o.study, o.schemes[s]), o.where,
                                                   "anti_chatter.evaluation_set", {"controller.s_eps", "scheme"});
      members = set.size();
      for (int r = -1; r < static_cast<int>(o.rules.size()); ++r) {
        std::vector<std::string> fields = {"controller.s_eps"};
        std::vector<nlohmann::json> values = {o.s_eps[i]};
        if (r >= 0) {
          const AntiChatterRule& rule = o.rules[r];
          const CsfPoint& p = design[s * o.rules.size() + r][i];
          fields.insert(fields.end(), rule.fixed_fields.begin(), rule.fixed_fields.end());
          values.insert(values.end(), rule.fixed_values.begin(), rule.fixed_values.end());
          fields.push_back("controller." + rule.variable);
          values.push_back(p.chatter_free_in_range ? p.required_c_SF : rule.upper);
        }
        const std::vector<SimulationConfig> member_configs = SetConfigs(set, fields, values);
        configs.insert(configs.end(), member_configs.begin(), member_configs.end());
        jobs.push_back({o.s_eps[i], s, r});
      }
    }
  }
  if (o.progress) std::cerr << "famvr: anti-chatter: evaluation, " << configs.size() << " simulations\n";
  const std::vector<SimulationResult> results = SimulateAll(configs, o.threads, /*across_ranks=*/true);
  summary.simulations += static_cast<long>(results.size());
  for (size_t j = 0; j < jobs.size(); ++j) {
    const Job& job = jobs[j];
    for (size_t m = 0; m < members; ++m) {
      AntiChatterRow row;
      row.s_eps = job.s_eps;
      row.scheme = o.schemes[job.scheme];
      row.label = o.evaluation_labels[m];
      row.result = results[j * members + m];
      if (job.rule < 0) {
        row.rule = "none";
        row.variable = "";
        row.value = 0.0;
        row.chatter_free_in_range = row.result.chatter == false;
      } else {
        const AntiChatterRule& rule = o.rules[job.rule];
        size_t i = 0;
        while (o.s_eps[i] != job.s_eps) ++i;
        const CsfPoint& p = design[job.scheme * o.rules.size() + job.rule][i];
        row.rule = rule.name;
        row.variable = rule.variable;
        row.value = p.chatter_free_in_range ? p.required_c_SF : rule.upper;
        row.chatter_free_in_range = p.chatter_free_in_range;
      }
      summary.rows.push_back(std::move(row));
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace famvr
