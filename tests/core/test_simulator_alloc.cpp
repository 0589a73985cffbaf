// The simulation step does not allocate: counts calls of the global operator new
// (replaced in this test program only) while stepping.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>

#include "core/simulator.h"
#include "tests/support/test_fixtures.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace famvr {
namespace {

class CountingTrace : public TraceSink {
 public:
  void Record(const TraceSample& s) override {
    sum += s.theta_rad + s.P_plus_pa[0];
    ++count;
  }
  double sum = 0.0;
  long count = 0;
};

/// The heap allocations made while `simulation` steps to its end (the hot loop must make none).
long AllocationsWhileStepping(ClosedLoopSimulation& simulation, TraceSink* trace) {
  const long before = g_allocations.load();
  while (!simulation.done()) simulation.Step(trace);
  return g_allocations.load() - before;
}

TEST(SimulatorAllocation, StepNeverAllocates) {
  // The counter works: a vector allocates.
  const long before_check = g_allocations.load();
  {
    std::vector<double> v(10);
    EXPECT_EQ(v.size(), 10u);
  }
  ASSERT_GT(g_allocations.load(), before_check);

  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    for (const bool tracing : {false, true}) {
      SimulationConfig c;
      c.truth = testing::LatexActuator();
      c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
      c.scheme = scheme;
      c.trajectory = LiftTrajectory{-15.0 * std::numbers::pi / 180, 15.0 * std::numbers::pi / 180, 1.0};
      ClosedLoopSimulation simulation(c);
      CountingTrace trace;
      EXPECT_EQ(AllocationsWhileStepping(simulation, tracing ? &trace : nullptr), 0)
          << SchemeName(scheme) << (tracing ? " with trace" : "");
      EXPECT_EQ(simulation.Result().steps, 3500);
      if (tracing) {
        EXPECT_EQ(trace.count, 3500);
      }
    }
  }
}

TEST(SimulatorAllocation, ResistiveBundlesNeverAllocate) {
  // Fixed-end MUs (X25-X29: vented MUs' -R in the force terms, X27 recruitment, net solves X28,
  // the bulge per sample), modelled and ignored, identical and two-group bundles, study and air paths.
  const Actuator fixed_end = testing::LatexActuator().WithResistance(ResistiveParameters{200.0, 2e-4, 0.04, 50.0});
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    for (const bool modelled : {false, true}) {
      for (const bool listed : {false, true}) {
        SimulationConfig c;
        c.truth = fixed_end;
        c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.0);
        c.controller_model.model_resistance = modelled;
        c.scheme = scheme;
        c.trajectory = LiftTrajectory{0.0, 40.0 * std::numbers::pi / 180, 1.0};
        if (listed) {
          c.bundle_plus.units.Add(fixed_end, 1);
          c.bundle_plus.units.Add(testing::LatexActuator(), 2);
          c.bundle_minus = c.bundle_plus;
          c.fluid_valve.fluid = FluidModel::kAir;
          c.fluid_valve.valve = ValveModel::kIso6358;
        }
        ClosedLoopSimulation simulation(c);
        CountingTrace trace;
        EXPECT_EQ(AllocationsWhileStepping(simulation, &trace), 0) << SchemeName(scheme) << modelled << listed;
        EXPECT_GT(simulation.Result().max_bulge_mm, 0.0);
      }
    }
  }
}

TEST(SimulatorAllocation, SwitchingRulesNeverAllocate) {
  // Hysteresis and dwell (X1-X4) are per-bundle state of fixed size; the under_eps lift
  // switches often, inside the band too.
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly}) {
    SimulationConfig c;
    c.truth = testing::LatexActuator();
    c.controller_model = SpecForScenario(ModelScenario::kUnderEps, 1.0);
    c.scheme = scheme;
    c.trajectory = LiftTrajectory{0.0, 36.0 * std::numbers::pi / 180, 2.0};
    c.switching = SwitchingRule{0.05, 0.02};
    ClosedLoopSimulation simulation(c);
    EXPECT_EQ(AllocationsWhileStepping(simulation, nullptr), 0) << SchemeName(scheme);
    EXPECT_GT(simulation.Result().switches_plus, 0);
  }
}

TEST(SimulatorAllocation, UnequalBundlesNeverAllocate) {
  // A two-size bundle (X20-X23: one smaller MU, then two default ones; per-group force
  // terms and volumes in fixed arrays), on the study's integration and on the air path
  // with ISO 6358 valves (X5-X10, each MU's own volume).
  ActuatorGeometry small_geometry;
  small_geometry.r0_m = 0.0045;
  const Actuator small(small_geometry, FitCurve::Polynomial(std::array<double, 3>{0.0, 3.4536363e-4, -5.8054436e-11}),
                       FitCurve::Polynomial(std::array<double, 4>{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19}));
  for (RecruitmentScheme scheme : {RecruitmentScheme::kBatch, RecruitmentScheme::kOrderly, RecruitmentScheme::kSemu}) {
    for (const bool air : {false, true}) {
      SimulationConfig c;
      c.truth = testing::LatexActuator();
      c.controller_model = SpecForScenario(ModelScenario::kCorrected, 1.1);
      c.scheme = scheme;
      c.trajectory = LiftTrajectory{-10.0 * std::numbers::pi / 180, 40.0 * std::numbers::pi / 180, 2.0};
      c.bundle_plus.units.Add(small, 1);
      c.bundle_plus.units.Add(testing::LatexActuator(), 2);
      c.bundle_minus = c.bundle_plus;
      if (air) {
        c.fluid_valve.fluid = FluidModel::kAir;
        c.fluid_valve.valve = ValveModel::kIso6358;
      }
      ClosedLoopSimulation simulation(c);
      CountingTrace trace;
      EXPECT_EQ(AllocationsWhileStepping(simulation, &trace), 0) << SchemeName(scheme) << (air ? " air" : "");
      EXPECT_EQ(trace.count, simulation.total_steps());
      if (scheme != RecruitmentScheme::kSemu) {
        EXPECT_GT(simulation.Result().switches_plus, 0);
      }
    }
  }
}

}  // namespace
}  // namespace famvr
