// Issue 12 (hot path): the simulation step was made leaner, and the pressure
// solve now starts from an extrapolated pressure with a closed-form dF/dP, which
// moves the last bits of the results. Every Figure 11 point (docs/model.md section 10)
// must still agree with the previous main (commit 4a1833d, before those changes):
// efficiency (E5) and IAE within 1e-9 relative, the switch counts, chatter flag,
// recruitment and step count exactly. The reference is that commit's own output
// (tests/data/fig11_results_4a1833d.csv, its header says how it was made), run
// here through the sweep engine with per-point configurations built lazily.
//
// The switching-rule path (hysteresis, minimum dwell: X1-X4) then took the same
// cached terms and extrapolated warm start (issue 12, second part): its sweep
// tests/data/switching_rules_study.json must agree in the same way with main
// before that change (commit fe10649, tests/data/switching_rules_fe10649.csv).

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
std::vector<std::vector<std::string>> ReferenceTable(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  for (auto& row : testing::ReadCsv(std::string(FAMVR_SOURCE_DIR) + "/tests/data/" + csv)) {
    if (!row.empty() && !row[0].empty() && row[0][0] == '#') continue;
    rows.push_back(std::move(row));
  }
  return rows;
}

bool WithinRelative(double value, double reference, double tolerance) {
  return std::abs(value - reference) <= tolerance * std::abs(reference);
}

/// Runs the sweep `study_file` and compares every point with the reference `csv` made
/// by commit `commit`: the four energies and errors within 1e-9 relative, the integer
/// metrics exactly. Returns the number of compared values.
size_t ExpectSweepAgreesWithReference(const std::string& study_file, const std::string& csv,
                                      const std::string& commit) {
  const std::vector<std::vector<std::string>> reference = ReferenceTable(csv);
  const SimulationSweepStudy study = LoadSimulationSweepStudy(std::string(FAMVR_SOURCE_DIR) + "/" + study_file);
  EXPECT_EQ(reference.size(), study.space.size() + 1);  // header + one row per point
  if (reference.size() != study.space.size() + 1) return 0;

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
  EXPECT_EQ(header.size(), fields + metrics.size());
  if (header.size() != fields + metrics.size()) return 0;
  for (size_t m = 0; m < metrics.size(); ++m) EXPECT_EQ(header[fields + m], metrics[m].name);
  EXPECT_EQ(result.table.rows.size(), study.space.size());

  size_t compared = 0;
  double worst_efficiency = 0.0, worst_iae = 0.0;
  for (size_t p = 0; p < result.table.rows.size() && p + 1 < reference.size(); ++p) {
    const std::vector<std::string>& expected = reference[p + 1];
    const SweepRow& row = result.table.rows[p];
    EXPECT_EQ(row.point, p);
    for (size_t j = 0; j < fields; ++j) EXPECT_EQ(SweepValueText(row.values[j]), expected[j]) << "point " << p;
    for (size_t m = 0; m < metrics.size(); ++m) {
      const double want = std::strtod(expected[fields + m].c_str(), nullptr);
      const double got = row.metrics[m];
      const std::string& name = metrics[m].name;
      if (name == "efficiency" || name == "IAE_rad_s" || name == "W_out_J" || name == "E_in_J") {
        EXPECT_TRUE(WithinRelative(got, want, 1e-9))
            << "point " << p << " " << name << ": " << got << " vs " << want << " (" << commit << ")";
        const double relative = std::abs(got - want) / std::abs(want);
        if (name == "efficiency") worst_efficiency = std::max(worst_efficiency, relative);
        if (name == "IAE_rad_s") worst_iae = std::max(worst_iae, relative);
      } else {  // switches, reversals, chatter, max units, steps: integers, exactly
        EXPECT_EQ(got, want) << "point " << p << " " << name;
      }
      ++compared;
    }
  }
  std::printf("%s vs %s: largest relative difference, efficiency %.3g, IAE %.3g\n", study_file.c_str(), commit.c_str(),
              worst_efficiency, worst_iae);
  return compared;
}

TEST(Fig11PreviousMain, EveryPointAgreesWithCommit4a1833d) {
  const size_t compared =
      ExpectSweepAgreesWithReference("studies-data/fig11.json", "fig11_results_4a1833d.csv", "4a1833d");
  EXPECT_EQ(compared, 1200 * SimulationSweepMetrics().size());
}

TEST(Fig11PreviousMain, SwitchingRulePathAgreesWithCommitFe10649) {
  const size_t compared =
      ExpectSweepAgreesWithReference("tests/data/switching_rules_study.json", "switching_rules_fe10649.csv", "fe10649");
  EXPECT_EQ(compared, 72 * SimulationSweepMetrics().size());
}

}  // namespace
}  // namespace famvr
