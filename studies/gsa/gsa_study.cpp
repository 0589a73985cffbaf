#include "studies/gsa/gsa_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "base/input_error.h"
#include "core/simulator.h"
#include "studies/io/actuator_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/number_format.h"
#include "studies/sampling/morris_design.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_metrics.h"
#include "studies/sweep/sweep_results.h"
#include "studies/sweep/sweep_space.h"

namespace famvr {

namespace {

using nlohmann::json;

bool IsPowerOfTwo(size_t n) { return n > 0 && (n & (n - 1)) == 0; }

std::vector<Factor> UniformFactors(size_t d, double a, double b) {
  std::vector<Factor> list;
  for (size_t i = 0; i < d; ++i) {
    const json spec = {{"dist", "uniform"}, {"a", a}, {"b", b}};
    std::string name = "x";  // (built up in two steps: GCC 12 warns falsely on "x" + to_string)
    name += std::to_string(i + 1);
    list.push_back({name, ParseDistribution(spec, "(built in)", "x"), 0});
  }
  return list;
}

uint64_t ReadSeed(const FieldReader& g) {
  const json& v = g.Get("seed");
  const bool ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
  if (!ok) g.Fail("seed", "expected an integer >= 0, got " + JsonValueText(v));
  return v.get<uint64_t>();
}

/// Checks that the study accepts every factor at its check values (each run).
void CheckFactorFields(const GsaStudy& study, const FieldReader& factors_reader) {
  for (const StudyRun& run : study.runs) {
    for (const Factor& f : study.gsa.factors.factors) {
      for (const json& value : f.distribution.check_values) {
        try {
          ParseSimulationConfig(StudyAtPoint(run.spec, {f.field}, {value}), "the study");
        } catch (const InputError& e) {
          factors_reader.Fail(f.field, "setting \"" + f.field + "\" to " + JsonValueText(value) +
                                           (study.named_runs ? " in run " + run.name : std::string()) +
                                           " gives an invalid study (is the field path right?): " + e.what());
        }
      }
    }
  }
}

json WithoutProvenance(json study) {
  for (const char* key : {"actuator", "arm", "controller_actuator"}) {
    if (study.contains(key) && study[key].is_object()) study[key].erase("file");
  }
  if (study.contains("gsa") && study["gsa"].is_object() && study["gsa"].contains("factors") &&
      study["gsa"]["factors"].is_object()) {
    for (auto& item : study["gsa"]["factors"].items()) {  // a fit factor: its contents are in "fit"
      json& f = item.value();
      if (f.is_object() && f.value("dist", json()) == "fit" && f.contains("fit")) f.erase("file");
    }
  }
  if (study.contains("runs") && study["runs"].is_array()) {
    for (json& run : study["runs"]) {
      for (const char* key : {"actuator", "arm", "controller_actuator"}) {
        if (run.is_object() && run.contains(key) && run[key].is_object()) run[key].erase("file");
      }
    }
  }
  return study;
}

}  // namespace

const std::vector<std::string>& GsaSimulationOutputs(bool resistive) {
  static const std::array<std::vector<std::string>, 2> outputs = [] {
    std::array<std::vector<std::string>, 2> names;
    for (const SimulationMetric& m : SimulationMetricsWith(kGsaOutput)) names[0].emplace_back(m.name);
    names[1] = names[0];
    for (const SimulationMetric& m : SimulationMetricsWith(kGsaResistiveColumn)) names[1].emplace_back(m.name);
    return names;
  }();
  return outputs[resistive ? 1 : 0];
}

size_t GsaStudy::design_rows() const {
  const size_t d = gsa.factors.size();
  return gsa.method == GsaMethod::kSobol ? gsa.N * SaltelliBlockSize(d, gsa.second_order)
                                         : static_cast<size_t>(gsa.trajectories) * (d + 1);
}

GsaStudy ParseGsaStudy(const json& resolved, const std::string& file) {
  const FieldReader top(resolved, file);
  GsaStudy study;
  study.file = file;
  study.resolved = resolved;
  const FieldReader g = top.Object("gsa");
  g.RejectUnknownKeys({"method", "N", "seed", "design", "bootstrap", "outputs", "factors", "levels", "trajectories",
                       "model", "second_order"});
  GsaSettings& s = study.gsa;

  // Model.
  if (g.Has("model")) {
    const json& m = g.Get("model");
    if (m == "ishigami") {
      s.model = GsaModel::kIshigami;
    } else if (m == "simulation") {
      s.model = GsaModel::kSimulation;
    } else if (m.is_object() && m.size() == 1 && m.contains("sobol_g")) {
      s.model = GsaModel::kSobolG;
      const FieldReader model = g.Object("model");
      s.g_a = model.NumberArray("sobol_g");
      if (s.g_a.empty()) model.Fail("sobol_g", "expected at least one a_i, got []");
      for (size_t i = 0; i < s.g_a.size(); ++i) {
        if (!(s.g_a[i] >= 0.0)) {
          model.Fail("sobol_g[" + std::to_string(i) + "]", "a_i must be >= 0, got " + FormatNumber(s.g_a[i]));
        }
      }
    } else {
      g.Fail("model", "expected \"simulation\", \"ishigami\" or {\"sobol_g\": [a_1, ...]}, got " + JsonValueText(m));
    }
  }
  const bool test_model = s.model != GsaModel::kSimulation;
  if (test_model) {
    top.RejectUnknownKeys({"name", "description", "gsa"});
    if (g.Has("factors")) {
      g.Fail("factors", std::string("the ") + (s.model == GsaModel::kIshigami ? "Ishigami" : "G") +
                            " function has fixed factors x1 ... xd; remove \"factors\"");
    }
    s.factors = MakeFactorSet(s.model == GsaModel::kIshigami ? UniformFactors(3, -std::numbers::pi, std::numbers::pi)
                                                             : UniformFactors(s.g_a.size(), 0.0, 1.0));
  } else {
    // The study's actuator is the frame of a `fit` factor's draws (geometry, pressure range).
    std::optional<ActuatorData> actuator;
    if (resolved.contains("actuator") && resolved["actuator"].is_object()) {
      json data = resolved["actuator"];
      data.erase("file");
      actuator = ParseActuatorJson(data, file + ": actuator");
    }
    DistributionContext context;
    if (actuator) context.actuator = &*actuator;
    s.factors = ParseFactorSet(g.Get("factors"), file, g.FieldPath("factors"), context);
    const FieldReader factors_reader(g.Get("factors"), file, g.FieldPath("factors"));
    for (const Factor& f : s.factors.factors) {
      if (!f.distribution.fit) continue;
      // X11: the draw is the plant's actuator; the controller keeps the study's actuator
      // (or "controller_actuator"), as robust-csf keeps the nominal fit.
      if (f.field != "actuator") {
        factors_reader.Fail(f.field,
                            "a \"fit\" distribution draws the plant's actuator: its field must be "
                            "\"actuator\", got \"" +
                                f.field + "\"");
      }
      // A listed bundle (section 16) gives each MU its own actuator file: the fit's draws would
      // not reach the plant (the factor would do nothing), so it is refused, not ignored.
      const auto listed_bundle = [](const json& where) -> std::string {
        for (const char* key : {"bundle", "bundle_plus", "bundle_minus"}) {
          if (where.contains(key) && where[key].is_object() && where[key].contains("units")) return key;
        }
        return "";
      };
      std::string listed = listed_bundle(resolved);
      if (listed.empty() && resolved.contains("runs") && resolved["runs"].is_array()) {
        for (const json& run : resolved["runs"]) {
          if (run.is_object() && listed.empty()) listed = listed_bundle(run);
        }
      }
      if (!listed.empty()) {
        factors_reader.Fail(f.field, "the \"fit\" factor draws the study's actuator, but \"" + listed +
                                         "\" lists its MUs with their own actuators (the draws would be "
                                         "ignored); use a bundle of identical MUs or vary the MUs' fits as factors");
      }
      if (resolved.contains("runs") && resolved["runs"].is_array()) {
        for (const json& run : resolved["runs"]) {
          if (run.is_object() && run.contains("actuator")) {
            factors_reader.Fail(f.field, "the \"fit\" factor draws the actuator of every run; run " +
                                             JsonValueText(run.value("name", json())) +
                                             " sets its own \"actuator\" (set it at the top of the study)");
          }
        }
      }
    }
  }

  // Simulation runs.
  if (!test_model) {
    json base = resolved;
    base.erase("gsa");
    study.named_runs = base.contains("runs");
    study.runs = ExpandRuns(base, file);
    for (const StudyRun& run : study.runs) {
      try {
        const SimulationConfig config =
            ParseSimulationConfig(run.spec, file + (study.named_runs ? " run " + run.name : std::string()));
        study.resistive_columns = study.resistive_columns || SimulationHasResistance(config);
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (the study without \"gsa\" must be a valid simulation study)");
      }
    }
    CheckFactorFields(study, FieldReader(g.Get("factors"), file, g.FieldPath("factors")));
    for (const Factor& f : s.factors.factors) {  // section 17, as a sweep over these fields
      if (f.field.find("resistive") != std::string::npos || f.field.find("mounting") != std::string::npos) {
        study.resistive_columns = true;
      }
    }
  }

  // Outputs.
  const std::vector<std::string> allowed =
      test_model ? std::vector<std::string>{"y"} : GsaSimulationOutputs(study.resistive_columns);
  if (g.Has("outputs")) {
    const json& list = g.Get("outputs");
    if (!list.is_array() || list.empty()) g.Fail("outputs", "expected a non-empty array, got " + JsonValueText(list));
    std::string names;
    for (const std::string& n : allowed) names += (names.empty() ? "" : ", ") + n;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string key = "outputs[" + std::to_string(i) + "]";
      if (!list[i].is_string() ||
          std::find(allowed.begin(), allowed.end(), list[i].get<std::string>()) == allowed.end()) {
        const std::vector<std::string>& resistive = GsaSimulationOutputs(true);
        const bool needs_resistance =
            !test_model && std::find(resistive.begin(), resistive.end(), list[i]) != resistive.end();
        g.Fail(key, "unknown output " + JsonValueText(list[i]) + " (expected one of " + names + ")" +
                        (needs_resistance ? "; it is an output of a study whose MUs resist in compression (a "
                                            "fixed-end bundle of an actuator with a \"resistive\" block, or a "
                                            "factor on one of its parameters; docs/model.md section 17)"
                                          : ""));
      }
      if (std::find(s.outputs.begin(), s.outputs.end(), list[i].get<std::string>()) != s.outputs.end()) {
        g.Fail(key, "output " + JsonValueText(list[i]) + " is listed twice");
      }
      s.outputs.push_back(list[i].get<std::string>());
    }
  } else {
    s.outputs = allowed;
  }

  // Method and design size.
  const std::string method = g.Has("method") ? g.String("method") : "sobol";
  s.seed = ReadSeed(g);
  // At least 10 resamples: every index is reported with its intervals (0 would present a point
  // estimate as its own interval; docs/decisions.md).
  s.bootstrap = g.Has("bootstrap") ? g.Integer("bootstrap", 10, 100000) : 1000;
  if (method == "sobol") {
    s.method = GsaMethod::kSobol;
    if (g.Has("levels")) g.Fail("levels", "only for \"method\": \"morris\"");
    if (g.Has("trajectories")) g.Fail("trajectories", "only for \"method\": \"morris\"");
    s.second_order = g.Has("second_order") && g.Boolean("second_order");
    s.design = g.Has("design")
                   ? ParseBaseSampler(g.String("design"), file + ": field \"" + g.FieldPath("design") + "\"")
                   : BaseSampler::kSobol;
    const json& n = g.Get("N");
    if (!n.is_number_integer() || n.get<long long>() < 8)
      g.Fail("N", "expected an integer >= 8, got " + JsonValueText(n));
    s.N = static_cast<size_t>(n.get<long long>());
    // Refused rather than rounded: a Sobol' design is balanced only for N a power
    // of 2 (and so are its halves N/2, N/4, N/8 of the convergence table); rounding
    // silently would run a study other than the one written.
    if (s.design == BaseSampler::kSobol && !IsPowerOfTwo(s.N)) {
      size_t lower = 1;
      while (lower * 2 <= s.N) lower *= 2;
      g.Fail("N",
             "a Sobol' design needs N a power of 2 (its balance properties, and those of the convergence table's "
             "N/8 ... N/2, hold only then), got " +
                 std::to_string(s.N) + "; use " + std::to_string(lower) + " or " + std::to_string(lower * 2) +
                 ", or \"design\": \"random\" / \"lhs\"");
    }
    if (2 * s.factors.unit_dimension > MaxSobolDimension()) {
      g.Fail("factors", "too many unit columns for the Sobol' sequence (" +
                            std::to_string(2 * s.factors.unit_dimension) + " > " + std::to_string(MaxSobolDimension()) +
                            ")");
    }
  } else if (method == "morris") {
    s.method = GsaMethod::kMorris;
    if (g.Has("N")) g.Fail("N", "Morris screening uses \"trajectories\" (r) and \"levels\" (p), not N");
    if (g.Has("design")) g.Fail("design", "only for \"method\": \"sobol\" (Morris has its own trajectories)");
    if (g.Has("second_order")) {
      g.Fail("second_order",
             "only for \"method\": \"sobol\" (second-order indices S_ij need Saltelli's BA_i "
             "blocks; Morris screening has none), got " +
                 JsonValueText(g.Get("second_order")));
    }
    s.trajectories = g.Integer("trajectories", 2, 1'000'000);
    s.levels = g.Has("levels") ? g.Integer("levels", 2, 1000) : 4;
    if (s.levels % 2 != 0) {
      g.Fail("levels",
             "must be even (Delta = p / (2 (p - 1)) is then p/2 grid steps, so every move stays on the "
             "grid), got " +
                 std::to_string(s.levels));
    }
    for (const Factor& f : s.factors.factors) {
      if (!f.distribution.bounded) {
        g.Fail("factors." + f.field, "Morris screening needs a bounded distribution (its grid spans the support); \"" +
                                         f.distribution.type + "\" is unbounded (use truncnormal or uniform)");
      }
    }
  } else {
    g.Fail("method", "expected \"sobol\" or \"morris\", got \"" + method + "\"");
  }

  const size_t total = study.design_rows() * std::max<size_t>(1, study.runs.size());
  if (total > kMaxSweepPoints) {
    g.Fail(s.method == GsaMethod::kSobol ? "N" : "trajectories",
           "the study needs " + std::to_string(total) + " runs, more than " + std::to_string(kMaxSweepPoints));
  }
  study.study_id = StudyIdentity(WithoutProvenance(resolved));
  return study;
}

GsaStudy LoadGsaStudy(const std::string& file) {
  const json raw = ReadJsonFile(file);
  const FieldReader top(raw, file);
  if (!top.Has("gsa")) throw InputError(file + ": field \"gsa\" is missing (a gsa study is a study plus \"gsa\")");
  const json& g = raw["gsa"];
  const bool test_model = g.is_object() && g.contains("model") && g["model"] != "simulation";
  if (test_model) return ParseGsaStudy(raw, file);
  json resolved = ResolveStudyReferences(raw, file);
  // A `fit` factor's file (relative to the study) is read here and its contents kept in the
  // factor ("fit"), so DIR/study.json is self-contained and the study identity covers them.
  if (resolved["gsa"].is_object() && resolved["gsa"].contains("factors") && resolved["gsa"]["factors"].is_object()) {
    for (auto& item : resolved["gsa"]["factors"].items()) {
      json& f = item.value();
      if (!f.is_object() || f.value("dist", json()) != "fit" || f.contains("fit") || !f.contains("file") ||
          !f["file"].is_string()) {
        continue;
      }
      const std::string field = "gsa.factors." + item.key() + ".file";
      const std::filesystem::path p(f["file"].get<std::string>());
      const std::string path =
          p.is_absolute() ? p.string() : (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
      try {
        f["fit"] = ReadJsonFile(path);
      } catch (const InputError& e) {
        throw InputError(file + ": field \"" + field + "\": " + e.what());
      }
      f["file"] = path;
    }
  }
  return ParseGsaStudy(resolved, file);
}

UnitDesign GsaUnitDesign(const GsaStudy& study) {
  const GsaSettings& s = study.gsa;
  if (s.method == GsaMethod::kSobol) return SaltelliDesign(s.factors, s.N, s.design, s.seed, s.second_order);
  return MorrisDesign(s.factors, s.trajectories, s.levels, s.seed);
}

std::vector<std::vector<json>> GsaDesignValues(const GsaStudy& study, const UnitDesign& unit) {
  std::vector<std::vector<json>> values;
  values.reserve(unit.rows);
  std::vector<double> row(unit.columns);
  for (size_t i = 0; i < unit.rows; ++i) {
    std::copy(unit.row(i), unit.row(i) + unit.columns, row.begin());
    values.push_back(study.gsa.factors.Values(row));
  }
  return values;
}

}  // namespace famvr
