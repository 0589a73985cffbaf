// Force evaluations/s and pressure inversions/s of the actuator model.

#include <benchmark/benchmark.h>

#include <array>

#include "core/pressure_inversion.h"
#include "core/recruitment.h"

namespace {

famvr::Actuator Latex() {
  const std::array<double, 3> force{0.0, 6.877e-4, -1.156e-10};
  const std::array<double, 4> strain{0.0, 1.0617e-6, -1.4624e-12, 6.71e-19};
  return famvr::Actuator(famvr::ActuatorGeometry{}, famvr::FitCurve::Polynomial(force),
                         famvr::FitCurve::Polynomial(strain));
}

void BM_ForceFullModel(benchmark::State& state) {
  const famvr::Actuator a = Latex();
  double p = 300e3, eps = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.Force(p, eps));
    eps = eps > 0.2 ? 0.0 : eps + 1e-4;
  }
  state.counters["force_evals_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForceFullModel);

void BM_ForceHoistedPressure(benchmark::State& state) {
  const famvr::Actuator a = Latex();
  const auto terms = a.AtPressure(300e3);
  double eps = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a.Force(terms, eps));
    eps = eps > 0.2 ? 0.0 : eps + 1e-4;
  }
  state.counters["force_evals_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ForceHoistedPressure);

void BM_InversionCold(benchmark::State& state) {
  const famvr::Actuator a = Latex();
  double force = 50.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(famvr::SolvePressureForForce(a, force, 0.12, 1, 600e3));
    force = force > 250.0 ? 50.0 : force + 0.37;
  }
  state.counters["inversions_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InversionCold);

void BM_InversionWarm(benchmark::State& state) {
  const famvr::Actuator a = Latex();
  double force = 50.0, guess = -1.0;
  for (auto _ : state) {
    const auto s = famvr::SolvePressureForForce(a, force, 0.12, 1, 600e3, guess);
    guess = s.pressure_pa;
    benchmark::DoNotOptimize(s);
    force = force > 250.0 ? 50.0 : force + 0.05;  // slowly varying, as sample to sample
  }
  state.counters["inversions_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InversionWarm);

}  // namespace
