// Sweep throughput (issue 6): control steps/s of `famvr sweep` on a subset of
// Figure 11 (studies-data/fig11.json: every 4th duration 0.1 ... 10 s, ranges 10,
// 20, 30, 40 deg, batch / orderly / SEMU: 84 lifts) through the real sweep
// driver (OpenMP, partial file, result tables), on 1 thread and on all
// threads; prints the speed-up and the parallel efficiency at the end.
// The time is the driver's evaluation wall time (each point's configuration is
// built when it is evaluated, as in famvr sweep).

#include <benchmark/benchmark.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

#include "studies/sweep/simulation_sweep.h"

namespace {

famvr::SimulationSweepStudy Fig11Subset() {
  famvr::SimulationSweepStudy study =
      famvr::LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/studies-data/fig11.json");
  famvr::SweepSpace subset;
  subset.kind = famvr::SweepSpaceKind::kPoints;
  subset.fields = study.space.fields;
  const std::vector<size_t>& shape = study.space.shape;  // {25 durations, 16 ranges, 3 schemes}
  for (size_t i = 0; i < study.space.size(); ++i) {
    const size_t duration = i / (shape[1] * shape[2]);
    const size_t range = (i / shape[2]) % shape[1];
    if (duration % 4 == 0 && range % 5 == 0) subset.points.push_back(study.space.points[i]);
  }
  subset.shape = {subset.points.size()};
  study.space = subset;
  study.study_id = "bench";
  return study;
}

struct Rate {
  double steps_per_s = 0.0;      ///< per wall second
  double steps_per_cpu_s = 0.0;  ///< per CPU second of the process (all threads): per-core speed under other load
};

double ProcessCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
std::map<int, Rate> best;  // by thread count (the best repetition: least disturbed by other load)

void BM_SweepFig11Subset(benchmark::State& state) {
  static const famvr::SimulationSweepStudy study = Fig11Subset();
  const int threads = state.range(0) > 0 ? static_cast<int>(state.range(0)) : omp_get_max_threads();
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("famvr_sweep_bench_" + std::to_string(::getpid()) + "_" + std::to_string(threads)))
                              .string();
  double steps = 0.0, wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    famvr::SweepOptions options;
    options.out_dir = dir;
    options.threads = threads;
    options.progress = false;
    const double cpu_start = ProcessCpuSeconds();
    const famvr::SweepResult r = famvr::RunCheckedSimulationSweep(study, options);
    const double cpu_s = ProcessCpuSeconds() - cpu_start;
    state.SetIterationTime(r.wall_s);
    steps += r.steps;
    wall += r.wall_s;
    cpu += cpu_s;
    Rate& b = best[threads];
    b.steps_per_s = std::max(b.steps_per_s, r.steps_per_s());
    if (cpu_s > 0) b.steps_per_cpu_s = std::max(b.steps_per_cpu_s, r.steps / cpu_s);
  }
  std::filesystem::remove_all(dir);
  state.counters["threads"] = threads;
  state.counters["points"] = static_cast<double>(study.space.size());
  state.counters["steps_per_s"] = wall > 0 ? steps / wall : 0.0;
  state.counters["steps_per_s_per_thread"] = wall > 0 ? steps / wall / threads : 0.0;
  state.counters["steps_per_cpu_s"] = cpu > 0 ? steps / cpu : 0.0;
}

BENCHMARK(BM_SweepFig11Subset)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(0)  // 0: all threads (OMP_NUM_THREADS or all cores)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const int all = omp_get_max_threads();
  if (best.count(1) && best.count(all) && all > 1) {
    const double one = best[1].steps_per_s, many = best[all].steps_per_s;
    std::printf(
        "sweep throughput (best repetition): 1 thread %.3g control steps/s; %d threads %.3g control steps/s "
        "(%.3g per thread); speed-up %.2f, parallel efficiency %.0f %%\n",
        one, all, many, many / all, many / one, 100.0 * many / one / all);
    std::printf(
        "per CPU second (independent of other load on the machine): 1 thread %.3g, %d threads %.3g control "
        "steps/s per core (%.0f %%)\n",
        best[1].steps_per_cpu_s, all, best[all].steps_per_cpu_s,
        100.0 * best[all].steps_per_cpu_s / best[1].steps_per_cpu_s);
    std::printf("(wall-time speed-up is meaningful only on an otherwise idle machine; load average: see the header)\n");
  } else if (best.count(1)) {
    std::printf("sweep throughput: 1 thread %.3g control steps/s, %.3g per CPU second (one core: no speed-up)\n",
                best[1].steps_per_s, best[1].steps_per_cpu_s);
  }
  return 0;
}
