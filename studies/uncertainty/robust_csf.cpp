#include "studies/uncertainty/robust_csf.h"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "base/input_error.h"
#include "core/pid_controller.h"
#include "core/units.h"
#include "studies/distributed/mpi_session.h"
#include "studies/io/json_fields.h"
#include "studies/io/study_file.h"
#include "studies/sweep/point_evaluation.h"
#include "studies/sweep/simulation_sweep.h"
#include "studies/sweep/sweep_results.h"
#include "studies/sweep/sweep_space.h"
#include "studies/uncertainty/transition_risk.h"

namespace famvr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kCrossingGrid = 2001;
/// A sweep row in memory and on disk, about (the metrics, the point's fields, the CSV text).
constexpr double kSweepRowBytes = 600.0;
constexpr boost::uintmax_t kCrossingIterations = 200;

// Columns of SimulationSweepMetrics() (studies/sweep/simulation_metrics.h).
const size_t kEfficiency = SimulationSweepColumn("efficiency"), kIae = SimulationSweepColumn("IAE_rad_s"),
             kEnergyIn = SimulationSweepColumn("E_in_J"), kChatter = SimulationSweepColumn("chatter");

std::vector<double> ParseCsfGrid(const FieldReader& r) {
  if (!r.Has("c_SF"))
    r.Fail("c_SF", "missing: the c_SF search values, {\"from\": a, \"to\": b, \"count\": n} or {\"values\": [...]}");
  const FieldReader g = r.Object("c_SF");
  g.RejectUnknownKeys({"from", "to", "count", "values"});
  std::vector<double> values;
  if (g.Has("values")) {
    if (g.Has("from") || g.Has("to") || g.Has("count")) g.Fail("values", "give either values or from/to/count");
    values = g.NumberArray("values");
    if (values.empty()) g.Fail("values", "the c_SF range is empty (expected at least one value)");
  } else {
    const double from = g.PositiveNumber("from");
    const double to = g.PositiveNumber("to");
    const int count = g.Integer("count", 2, 1000);
    if (!(to > from)) {
      g.Fail("to", "the c_SF range is empty or reversed: to = " + JsonValueText(g.Get("to")) +
                       " must be above from = " + JsonValueText(g.Get("from")));
    }
    values = LinearSpacedValues(from, to, count);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0)) g.Fail("values", "c_SF must be > 0, got " + JsonValueText(values[i]));
    if (i > 0 && !(values[i] > values[i - 1])) g.Fail("values", "c_SF values must be strictly ascending");
  }
  return values;
}

}  // namespace

RobustCsfOptions ParseRobustCsfStudy(const nlohmann::json& resolved_study, const std::string& file) {
  const FieldReader top(resolved_study, file);
  if (top.Has("runs"))
    top.Fail("runs", "a robust-csf study has no runs (list its trajectories in robust_csf.trajectories)");
  if (!top.Has("robust_csf")) top.Fail("robust_csf", "missing: a robust-csf study needs a \"robust_csf\" object");
  const FieldReader r = top.Object("robust_csf");
  r.RejectUnknownKeys({"fit", "draws", "seed", "alpha", "c_SF", "tolerance", "trajectories"});
  RobustCsfOptions o;
  o.where = file;
  o.study = resolved_study;
  o.study.erase("robust_csf");
  const SimulationConfig base = ParseSimulationConfig(o.study, file);
  // The drawn plant replaces the study's actuator in the MUs of an unlisted bundle only (section 16):
  // with a listed bundle every draw would be silently ignored (issue 28).
  if (base.bundle_plus.listed() || base.bundle_minus.listed()) {
    const char* field = top.Has("bundle") ? "bundle" : base.bundle_plus.listed() ? "bundle_plus" : "bundle_minus";
    top.Fail(field,
             "a robust-csf study draws the plant's actuator from the fit (X11), which a bundle that lists its MUs "
             "(docs/model.md section 16) would ignore: remove the listed bundle (per-MU fit draws are not supported)");
  }
  if (base.controller_model.uncorrected) {
    top.Fail("controller.scenario", "the uncorrected controller (ideal model E11) does not use the fit");
  }
  nlohmann::json actuator = o.study.at("actuator");
  actuator.erase("file");
  o.study_actuator = ParseActuatorJson(actuator, file + ": actuator");
  if (r.Has("fit")) {
    const std::string fit = r.String("fit");
    const std::filesystem::path p(fit);
    o.fit_file = p.is_absolute() ? fit : (std::filesystem::path(file).parent_path() / p).string();
  }
  if (r.Has("draws")) o.draws = r.Integer("draws", 1, 100'000'000);
  if (r.Has("seed")) {
    const nlohmann::json& s = r.Get("seed");
    if (!s.is_number_integer() || (s.is_number_integer() && !s.is_number_unsigned() && s.get<long long>() < 0)) {
      r.Fail("seed", "expected a non-negative integer, got " + JsonValueText(s));
    }
    o.seed = s.get<std::uint64_t>();
  }
  if (r.Has("alpha")) o.alpha = r.NumberInRange("alpha", 0.0, 1.0);
  o.c_SF_grid = ParseCsfGrid(r);
  if (o.c_SF_grid.size() < 2) r.Fail("c_SF", "the search needs at least two c_SF values");
  if (r.Has("tolerance")) o.tolerance = r.PositiveNumber("tolerance");
  if (!(o.tolerance < o.c_SF_grid.back() - o.c_SF_grid.front())) {
    r.Fail("tolerance", "must be below the c_SF range " + std::to_string(o.c_SF_grid.back() - o.c_SF_grid.front()));
  }
  if (!r.Has("trajectories")) r.Fail("trajectories", "missing: the trajectories (a space, as in tune-csf)");
  o.set = ParseTrajectorySet(r.Get("trajectories"), o.study, file, r.FieldPath("trajectories"),
                             {"controller.c_SF", "actuator"});
  for (const std::string& field : o.set.space.fields) {
    if (field.rfind("actuator", 0) == 0) {
      r.Fail("trajectories", "a member may not set \"" + field + "\" (the plant's actuator is drawn from the fit)");
    }
  }
  return o;
}

std::vector<LiftCrossing> QuasiStaticCrossings(const SimulationConfig& config, const Actuator& model) {
  std::vector<LiftCrossing> crossings;
  if (config.scheme == RecruitmentScheme::kSemu) return crossings;
  const double lo = std::min(config.trajectory.theta_start_rad, config.trajectory.theta_end_rad);
  const double hi = std::max(config.trajectory.theta_start_rad, config.trajectory.theta_end_rad);
  if (!(hi > lo)) return crossings;
  const double r_over_l0 = config.arm.r_pulley_m / model.geometry().l0_m;
  const double p_sys = config.arm.P_sys_Pa;
  for (int k = 1; k < config.arm.units_per_bundle; ++k) {
    // g(theta) = U_g(theta) - k F_max(eps(theta)): the + bundle's demand meets k units' capacity.
    const auto g = [&](double theta) {
      return GravityCompensationForce(config.arm, theta) - k * model.MaxForce(p_sys, r_over_l0 * theta);
    };
    double previous_theta = lo, previous = g(lo);
    for (int i = 1; i < kCrossingGrid; ++i) {
      const double theta = lo + (hi - lo) * i / (kCrossingGrid - 1);
      const double value = g(theta);
      if ((previous < 0.0) != (value < 0.0)) {
        // TOMS 748 (Alefeld, Potra, Shi) on the bracket of the sign change, to 50 bits.
        boost::uintmax_t iterations = kCrossingIterations;
        const std::pair<double, double> bracket = boost::math::tools::toms748_solve(
            g, previous_theta, theta, previous, value, boost::math::tools::eps_tolerance<double>(50), iterations);
        const double root = 0.5 * (bracket.first + bracket.second);
        crossings.push_back({k, root * kRadToDeg, r_over_l0 * root});
      }
      previous_theta = theta;
      previous = value;
    }
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const LiftCrossing& x, const LiftCrossing& y) { return x.theta_deg < y.theta_deg; });
  return crossings;
}

ChatterAtCsf ChatterOverDraws(double c_SF, const std::vector<std::vector<bool>>& chatter) {
  ChatterAtCsf p;
  p.c_SF = c_SF;
  const size_t draws = chatter.empty() ? 0 : chatter.front().size();
  p.draws = static_cast<long>(draws);
  for (size_t d = 0; d < draws; ++d) {
    bool any = false;  // X17: the draw chatters when any trajectory of the set chatters on it
    for (const std::vector<bool>& member : chatter) {
      if (member.size() != draws) throw std::invalid_argument("ChatterOverDraws: rows of unequal length");
      ++p.runs;
      p.chatter_runs += member[d];
      any = any || member[d];
    }
    p.chatter += any;
  }
  p.p_chatter = WilsonInterval(p.chatter, p.draws);
  p.p_upper_cp = ClopperPearsonUpper(p.chatter, p.draws);
  return p;
}

double RobustCsfOf(const std::vector<ChatterAtCsf>& points, double alpha) {
  double robust = kNaN;
  for (auto it = points.rbegin(); it != points.rend(); ++it) {
    if (!it->in_grid) continue;
    if (!(it->p_upper_cp <= alpha)) break;
    robust = it->c_SF;
  }
  return robust;
}

const ChatterAtCsf* RobustCsfSummary::At(double c_SF) const {
  for (const ChatterAtCsf& p : points) {
    if (p.c_SF == c_SF) return &p;
  }
  return nullptr;
}

std::string RobustCsfSummary::BriefReport() const {
  std::ostringstream s;
  s << "robust-csf: ";
  if (found) {
    s << "robust c_SF " << robust_c_SF;
  } else {
    s << "no c_SF of the grid meets the target";
  }
  s << "; deterministic (tune-csf) ";
  if (deterministic.chatter_free_in_range) {
    s << deterministic.required_c_SF;
  } else {
    s << "none in range";
  }
  s << "; " << draw_stats.accepted << " draws (" << draw_stats.rejected << " rejected), " << points.size()
    << " c_SF values, " << simulations << " simulations";
  if (simulations_resumed > 0) s << " (" << simulations_resumed << " resumed)";
  s << " in " << wall_s << " s";
  if (!monotone) s << "; chatter is not monotone in c_SF";
  return s.str();
}

RobustCsfSummary ComputeRobustCsf(const FitDistribution& fit, const RobustCsfOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  RobustCsfSummary summary;
  const int threads = o.threads > 0 ? o.threads : DefaultSweepThreads();
  if (o.draws <= 0) throw InputError(o.where + ": draws must be >= 1, got " + std::to_string(o.draws));
  // Refuse up front what cannot fit in memory: the draws, and the sweep's rows (as famvr sweep's limit).
  RefuseUnaffordableDraws(o.where + ": " + o.draws_name, o.draws);
  const double sweep_points =
      static_cast<double>(o.c_SF_grid.size() + 2) * static_cast<double>(o.set.size()) * static_cast<double>(o.draws);
  if (sweep_points > static_cast<double>(kMaxSweepPoints)) {
    std::ostringstream m;
    m << o.where << ": " << o.draws_name << " " << o.draws << " x " << o.set.size() << " trajectories x up to "
      << o.c_SF_grid.size() + 2 << " c_SF values = " << sweep_points << " simulations (about "
      << sweep_points * kSweepRowBytes / 1e9 << " GB of results); at most " << kMaxSweepPoints
      << " points in one sweep: at most "
      << static_cast<long>(static_cast<double>(kMaxSweepPoints) /
                           (static_cast<double>(o.c_SF_grid.size() + 2) * static_cast<double>(o.set.size())))
      << " draws";
    throw InputError(m.str());
  }

  // Plants drawn from the fit (X11); identical on every rank.
  const std::vector<Actuator> draws = fit.DrawMany(o.seed, o.draws, threads, &summary.draw_stats);
  const Actuator& nominal = fit.nominal().actuator;

  // The set on the nominal plant: the controller's model is always built from the nominal fit.
  TrajectorySet set = o.set;
  set.study["actuator"] = ActuatorToJson(fit.nominal());
  const SimulationConfig base = ParseSimulationConfig(set.study, o.where);
  summary.draw_shift = DrawShift(nominal, draws, base.arm.P_sys_Pa);

  // The deterministic answer: tune-csf's bisection on the nominal plant.
  CsfCurveOptions csf;
  csf.where = o.where;
  csf.s_eps = {base.controller_model.s_eps};
  csf.c_SF_lower = o.c_SF_grid.front();
  csf.c_SF_upper = o.c_SF_grid.back();
  csf.tolerance = o.tolerance;
  csf.set = set;
  csf.threads = threads;
  csf.progress = o.progress && MpiSession::is_root();
  csf.progress_terminal = o.progress_terminal;
  const CsfCurveSummary curve = ComputeCsfCurve(csf);
  summary.deterministic = curve.points.at(0);
  summary.simulations += curve.simulations;

  // The c_SF values: the grid, 1 and the deterministic answer, on the same draws.
  std::vector<double> values = o.c_SF_grid;
  values.push_back(1.0);
  if (summary.deterministic.chatter_free_in_range) values.push_back(summary.deterministic.required_c_SF);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());

  const size_t members = set.size();
  const size_t draw_count = draws.size();
  std::vector<std::vector<SimulationConfig>> configs;
  for (double c : values) {
    configs.push_back(SetConfigs(set, {"controller.c_SF"}, {c}));
    for (SimulationConfig& config : configs.back()) config.controller_nominal = nominal;
  }

  SweepOptions sweep;
  sweep.space.kind = SweepSpaceKind::kGrid;
  sweep.space.fields = {"c_SF", "member", "draw"};
  sweep.space.shape = {values.size(), members, draw_count};
  sweep.space.points.reserve(values.size() * members * draw_count);
  for (double c : values) {
    for (size_t m = 0; m < members; ++m) {
      for (size_t d = 0; d < draw_count; ++d) sweep.space.points.push_back({c, m + 1, d});
    }
  }
  sweep.metrics = SimulationSweepMetrics();
  sweep.evaluate = [&](size_t point, const std::vector<nlohmann::json>&) {
    const size_t ci = point / (members * draw_count);
    const size_t m = (point / draw_count) % members;
    const size_t d = point % draw_count;
    SimulationConfig config = configs[ci][m];
    config.truth = draws[d];
    return SimulationSweepMetricValues(Simulate(config));
  };
  sweep.in_memory = o.out_dir.empty();  // a Python call without `out`: no files, nothing to resume
  if (!sweep.in_memory) sweep.out_dir = o.out_dir + "/runs";
  nlohmann::json identity = {{"study", o.study},
                             {"fit",
                              {{"blocked_force", FitCurveToJson(nominal.blocked_force_fit())},
                               {"free_strain", FitCurveToJson(nominal.free_strain_fit())},
                               {"dimension", fit.dimension()}}},
                             {"draws", o.draws},
                             {"seed", o.seed},
                             {"c_SF", values}};
  for (const char* key : {"actuator", "arm"}) {
    if (identity["study"].contains(key) && identity["study"][key].is_object()) identity["study"][key].erase("file");
  }
  sweep.study_id = StudyIdentity(identity);
  sweep.study_file = o.where;
  sweep.threads = threads;
  sweep.resume = o.resume;
  sweep.progress_label = "robust-csf";
  sweep.progress = o.progress;
  sweep.progress_terminal = o.progress_terminal;
  summary.sweep = RunSweep(sweep);
  // Every simulation the result rests on, those of an interrupted run taken from its partial file included.
  summary.simulations += static_cast<long>(summary.sweep.evaluated_points + summary.sweep.resumed_points);
  summary.simulations_resumed = static_cast<long>(summary.sweep.resumed_points);

  if (MpiSession::is_root()) {
    const std::vector<SweepRow>& rows = summary.sweep.table.rows;
    const auto metric = [&](size_t ci, size_t m, size_t d, size_t column) {
      return rows[(ci * members + m) * draw_count + d].metrics[column];
    };
    for (size_t ci = 0; ci < values.size(); ++ci) {
      std::vector<std::vector<bool>> chatter(members, std::vector<bool>(draw_count));
      double iae = 0.0, efficiency = 0.0, energy = 0.0;
      long with_energy = 0;
      for (size_t m = 0; m < members; ++m) {
        for (size_t d = 0; d < draw_count; ++d) {
          chatter[m][d] = metric(ci, m, d, kChatter) != 0.0;
          iae += metric(ci, m, d, kIae);
          energy += metric(ci, m, d, kEnergyIn);
          const double eta = metric(ci, m, d, kEfficiency);
          if (metric(ci, m, d, kEnergyIn) > 0.0 && std::isfinite(eta)) {
            efficiency += eta;
            ++with_energy;
          }
        }
      }
      ChatterAtCsf p = ChatterOverDraws(values[ci], chatter);
      p.in_grid = std::find(o.c_SF_grid.begin(), o.c_SF_grid.end(), values[ci]) != o.c_SF_grid.end();
      p.mean_IAE_rad_s = iae / static_cast<double>(p.runs);
      p.mean_E_in_J = energy / static_cast<double>(p.runs);
      p.mean_efficiency = with_energy > 0 ? efficiency / static_cast<double>(with_energy) : kNaN;
      summary.points.push_back(p);
    }
    // X18: the smallest grid value meeting the target at it and at every larger grid value.
    summary.robust_c_SF = RobustCsfOf(summary.points, o.alpha);
    summary.found = std::isfinite(summary.robust_c_SF);
    for (size_t i = 1; i < summary.points.size(); ++i) {
      if (summary.points[i].chatter > summary.points[i - 1].chatter) summary.monotone = false;
    }
    // Slow lifts: closed-loop chatter next to the static jump-up probability at the crossed transitions.
    for (size_t ci = 0; ci < values.size(); ++ci) {
      for (size_t m = 0; m < members; ++m) {
        const SimulationConfig& config = configs[ci][m];
        TrajectoryRisk t;
        t.member = m + 1;
        t.member_text = SweepPointText(set.space.fields, set.space.points[m]);
        t.scheme = std::string(SchemeName(config.scheme));
        t.duration_s = config.trajectory.duration_s;
        t.c_SF = values[ci];
        for (size_t d = 0; d < draw_count; ++d) {
          ++t.draws;
          if (metric(ci, m, d, kChatter) != 0.0) ++t.chatter;
        }
        t.p_chatter = WilsonInterval(t.chatter, t.draws);
        const Actuator model = BuildControllerModel(nominal, config.controller_model);
        t.crossings = QuasiStaticCrossings(config, model);
        std::vector<TransitionClassifier> classifiers;
        const BundleSpec spec{config.scheme, config.arm.units_per_bundle, config.arm.P_sys_Pa};
        for (const LiftCrossing& x : t.crossings) classifiers.emplace_back(model, spec, x.strain, x.from_state);
        for (const Actuator& truth : draws) {
          bool up = false;
          for (const TransitionClassifier& c : classifiers) up = up || c.Classify(truth) == TransitionOutcome::kJumpUp;
          t.static_jump_up += up;
        }
        t.p_static_jump_up = WilsonInterval(t.static_jump_up, static_cast<long>(draw_count));
        summary.trajectories.push_back(std::move(t));
      }
    }
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace famvr
