// Issue 12 (hot path): the simulation step was made leaner, and the pressure
// solve now starts from an extrapolated pressure with a closed-form dF/dP, which
// moves the last bits of the results. Every Figure 11 point (docs/model.md section 10)
// must still agree with the previous main (commit 4a1833d, before those changes):
// efficiency (E5) and IAE within 1e-9 relative, the switch counts, chatter flag,
// recruitment and step count exactly. The reference is that commit's own output
// (tests/data/fig11_results_4a1833d.csv, its header says how it was made), run
// here through the sweep engine with per-point configurations built lazily.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "studies/sweep/simulation_sweep.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

/// The reference CSV without its '#' provenance lines: header, then one row per point.
std::vector<std::vector<std::string>> ReferenceTable() {
  std::vector<std::vector<std::string>> rows;
  for (auto& row : testing::ReadCsv(std::string(FAMVR_SOURCE_DIR) + "/tests/data/fig11_results_4a1833d.csv")) {
    if (!row.empty() && !row[0].empty() && row[0][0] == '#') continue;
    rows.push_back(std::move(row));
  }
  return rows;
}

bool WithinRelative(double value, double reference, double tolerance) {
  return std::abs(value - reference) <= tolerance * std::abs(reference);
}

TEST(Fig11PreviousMain, EveryPointAgreesWithCommit4a1833d) {
  const std::vector<std::vector<std::string>> reference = ReferenceTable();
  const SimulationSweepStudy study = LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/studies/fig11.json");
  ASSERT_EQ(reference.size(), study.space.size() + 1);  // header + 1200 points

  const std::string dir = testing::UniqueTempPath("famvr_fig11_prev_", "sweep");
  std::filesystem::remove_all(dir);
  SweepOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.progress = false;
  const SweepResult result = RunSimulationSweep(study, options);
  std::filesystem::remove_all(dir);

  const std::vector<std::string>& header = reference[0];
  const std::vector<SweepMetric>& metrics = SimulationSweepMetrics();
  const size_t fields = study.space.fields.size();
  ASSERT_EQ(header.size(), fields + metrics.size());
  for (size_t m = 0; m < metrics.size(); ++m) ASSERT_EQ(header[fields + m], metrics[m].name);
  ASSERT_EQ(result.table.rows.size(), study.space.size());

  size_t compared = 0;
  double worst_efficiency = 0.0, worst_iae = 0.0;
  for (size_t p = 0; p < result.table.rows.size(); ++p) {
    const std::vector<std::string>& expected = reference[p + 1];
    const SweepRow& row = result.table.rows[p];
    ASSERT_EQ(row.point, p);
    for (size_t j = 0; j < fields; ++j) ASSERT_EQ(SweepValueText(row.values[j]), expected[j]) << "point " << p;
    for (size_t m = 0; m < metrics.size(); ++m) {
      const double want = std::strtod(expected[fields + m].c_str(), nullptr);
      const double got = row.metrics[m];
      const std::string& name = metrics[m].name;
      if (name == "efficiency" || name == "IAE_rad_s" || name == "W_out_J" || name == "E_in_J") {
        EXPECT_TRUE(WithinRelative(got, want, 1e-9))
            << "point " << p << " " << name << ": " << got << " vs " << want << " (4a1833d)";
        const double relative = std::abs(got - want) / std::abs(want);
        if (name == "efficiency") worst_efficiency = std::max(worst_efficiency, relative);
        if (name == "IAE_rad_s") worst_iae = std::max(worst_iae, relative);
      } else {  // switches, reversals, chatter, max units, steps: integers, exactly
        EXPECT_EQ(got, want) << "point " << p << " " << name;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, study.space.size() * metrics.size());
  std::printf("fig11 vs 4a1833d: largest relative difference, efficiency %.3g, IAE %.3g\n", worst_efficiency,
              worst_iae);
}

}  // namespace
}  // namespace famvr
