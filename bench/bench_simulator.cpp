// Control steps per second of the closed-loop simulation (docs/model.md section 10)
// on a Figure 11-like lift: -15 -> +15 deg in 1 s (+0.5 s and 2 s holds),
// Ts = 1 ms, one RK4 step per sample, c_SF = 1.1, corrected controller.

#include <benchmark/benchmark.h>

#include <array>
#include <numbers>

#include "core/simulator.h"

namespace {

famvr::SimulationConfig Fig11Lift(famvr::RecruitmentScheme scheme, double range_deg, double duration_s) {
  const std::array<double, 3> force{0.0, 6.877e-4, -1.156e-10};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  famvr::SimulationConfig c;
  c.truth = famvr::Actuator(famvr::ActuatorGeometry{}, famvr::FitCurve::Polynomial(force),
                            famvr::FitCurve::Polynomial(strain));
  c.controller_model = famvr::SpecForScenario(famvr::ModelScenario::kCorrected, 1.1);
  c.scheme = scheme;
  const double half = 0.5 * range_deg * std::numbers::pi / 180.0;
  c.trajectory = famvr::LiftTrajectory{-half, half, duration_s};
  return c;
}

void BM_Simulate(benchmark::State& state, famvr::RecruitmentScheme scheme, double range_deg, double duration_s) {
  const famvr::SimulationConfig config = Fig11Lift(scheme, range_deg, duration_s);
  long steps = 0;
  for (auto _ : state) {
    const famvr::SimulationResult r = famvr::Simulate(config);
    benchmark::DoNotOptimize(r.IAE_rad_s);
    steps += r.steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Simulate, batch_30deg_1s, famvr::RecruitmentScheme::kBatch, 30.0, 1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, orderly_30deg_1s, famvr::RecruitmentScheme::kOrderly, 30.0, 1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, semu_30deg_1s, famvr::RecruitmentScheme::kSemu, 30.0, 1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, batch_10deg_10s, famvr::RecruitmentScheme::kBatch, 10.0, 10.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Simulate, orderly_40deg_0 .1s, famvr::RecruitmentScheme::kOrderly, 40.0, 0.1)
    ->Unit(benchmark::kMillisecond);

/// The same 30 deg, 1 s lift with the fluid and valve models of docs/model.md section 13 (X5-X10),
/// the parameters of studies-data/fig11_air.json (tau_v 5 ms; C = 4e-9 m^3/(s Pa), b_c = 0.3).
void BM_SimulateFluid(benchmark::State& state, famvr::RecruitmentScheme scheme, famvr::FluidModel fluid,
                      famvr::ValveModel valve) {
  famvr::SimulationConfig config = Fig11Lift(scheme, 30.0, 1.0);
  config.fluid_valve.fluid = fluid;
  config.fluid_valve.valve = valve;
  long steps = 0;
  for (auto _ : state) {
    const famvr::SimulationResult r = famvr::Simulate(config);
    benchmark::DoNotOptimize(r.IAE_rad_s);
    steps += r.steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_SimulateFluid, batch_incompressible_first_order, famvr::RecruitmentScheme::kBatch,
                  famvr::FluidModel::kIncompressible, famvr::ValveModel::kFirstOrder)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFluid, batch_air_ideal, famvr::RecruitmentScheme::kBatch, famvr::FluidModel::kAir,
                  famvr::ValveModel::kIdeal)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFluid, batch_air_first_order, famvr::RecruitmentScheme::kBatch, famvr::FluidModel::kAir,
                  famvr::ValveModel::kFirstOrder)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFluid, batch_air_iso6358, famvr::RecruitmentScheme::kBatch, famvr::FluidModel::kAir,
                  famvr::ValveModel::kIso6358)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFluid, orderly_air_iso6358, famvr::RecruitmentScheme::kOrderly, famvr::FluidModel::kAir,
                  famvr::ValveModel::kIso6358)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFluid, semu_air_iso6358, famvr::RecruitmentScheme::kSemu, famvr::FluidModel::kAir,
                  famvr::ValveModel::kIso6358)
    ->Unit(benchmark::kMillisecond);

}  // namespace
