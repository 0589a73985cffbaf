// The sweep driver (issue 6) with a synthetic evaluator: results are those of a
// serial evaluation, byte-identical for 1 and 2 threads, a killed (torn partial
// file) and resumed run equals an uninterrupted one, and shards merged equal a
// single run byte for byte.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "base/input_error.h"
#include "studies/common/progress.h"
#include "studies/sweep/sweep_driver.h"
#include "studies/sweep/sweep_partial.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

using nlohmann::json;
using testing::ReadWholeFile;

const std::vector<SweepMetric> kMetrics = {
    {"efficiency", SweepMetricKind::kReal},       {"IAE_rad_s", SweepMetricKind::kReal},
    {"W_out_J", SweepMetricKind::kReal},          {"E_in_J", SweepMetricKind::kReal},
    {"switches_plus", SweepMetricKind::kInteger}, {"reversals_plus", SweepMetricKind::kInteger},
    {"chatter", SweepMetricKind::kBoolean},       {"max_units_plus", SweepMetricKind::kInteger},
    {"steps", SweepMetricKind::kInteger}};

/// An analytic stand-in for the simulator: a nonlinear map iterated `steps`
/// times (the per-point cost, growing with x), so every metric depends on all
/// swept fields through many rounded operations.
std::vector<double> Synthetic(size_t point, const std::vector<json>& v) {
  const double x = v[0].get<double>();
  const double y = v[1].get<double>();
  const std::string mode = v[2].get<std::string>();
  const int m = mode == "a" ? 0 : mode == "b" ? 1 : 2;
  const int steps = 500 + static_cast<int>(400 * x);
  double q = y;
  double iae = 0.0;
  for (int k = 0; k < steps; ++k) {
    q += 1e-3 * (std::sin(q * x) - 0.1 * q + m);
    iae += std::fabs(q - y) * 1e-3;
  }
  const double w = q + m;
  const double e = 1.0 + x * x;
  return {w / e,
          iae,
          w,
          e,
          static_cast<double>(m + point % 3),
          static_cast<double>(point % 2),
          point % 5 == 0 ? 1.0 : 0.0,
          1.0 + m,
          static_cast<double>(steps)};
}

SweepSpace ToySpace() {
  return ParseSweepSpace(json::parse(R"({"grid": [
      {"field": "x", "from": 0.1, "to": 10, "count": 10, "spacing": "log"},
      {"field": "y", "from": -1, "to": 1, "count": 7},
      {"field": "mode", "values": ["a", "b", "c"]}]})"),
                         "toy.json", {});
}

std::string FreshDir(const std::string& name) {
  const std::string dir = testing::UniqueTempPath("famvr_sweep_", name);
  std::filesystem::remove_all(dir);
  return dir;
}

SweepOptions ToyOptions(const std::string& dir, int threads) {
  SweepOptions o;
  o.space = ToySpace();
  o.metrics = kMetrics;
  o.evaluate = Synthetic;
  o.out_dir = dir;
  o.study_id = StudyIdentity(json{{"toy", 1}});
  o.study_file = "toy.json";
  o.threads = threads;
  o.progress = false;
  return o;
}

struct Files {
  std::string csv;
  std::string json;
};
Files ReadResults(const std::string& dir) {
  return {ReadWholeFile(dir + "/results.csv"), ReadWholeFile(dir + "/results.json")};
}

TEST(SweepDriver, RowsAreTheSerialEvaluationInTheSpacesOrder) {
  const std::string dir = FreshDir("serial");
  const SweepResult r = RunSweep(ToyOptions(dir, 2));
  const SweepSpace space = ToySpace();
  ASSERT_EQ(r.table.rows.size(), space.size());
  EXPECT_EQ(r.evaluated_points, space.size());
  EXPECT_EQ(r.resumed_points, 0u);
  double steps = 0;
  for (size_t i = 0; i < space.size(); ++i) {
    EXPECT_EQ(r.table.rows[i].point, i);
    EXPECT_EQ(r.table.rows[i].values, space.points[i]);
    EXPECT_EQ(r.table.rows[i].metrics, Synthetic(i, space.points[i])) << "point " << i;
    steps += Synthetic(i, space.points[i]).back();
  }
  EXPECT_EQ(r.steps, steps);
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.partial.csv"));
  // The CSV: header of fields then metrics, one line per point, values round-trip.
  std::istringstream csv(ReadWholeFile(dir + "/results.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "x,y,mode,efficiency,IAE_rad_s,W_out_J,E_in_J,switches_plus,reversals_plus,chatter,"
            "max_units_plus,steps");
  std::getline(csv, line);  // point 0: x = 0.1, y = -1, mode a
  EXPECT_EQ(line.substr(0, 9), "0.1,-1,a,");
  const double efficiency = std::stod(line.substr(9, line.find(',', 9) - 9));
  EXPECT_EQ(efficiency, Synthetic(0, space.points[0])[0]);  // bit for bit
  size_t lines = 1;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, space.size());
  // The JSON table reads back to the same rows.
  const SweepTable back = ReadSweepTable(dir);
  EXPECT_EQ(back.study_id, r.table.study_id);
  ASSERT_EQ(back.rows.size(), space.size());
  for (size_t i = 0; i < space.size(); ++i) EXPECT_EQ(back.rows[i].metrics, r.table.rows[i].metrics);
  const json j = json::parse(ReadWholeFile(dir + "/results.json"));
  EXPECT_EQ(j["rows"][0]["chatter"], true);
  EXPECT_EQ(j["rows"][1]["chatter"], false);
  EXPECT_TRUE(j["rows"][1]["steps"].is_number_integer());
  EXPECT_EQ(j["space"]["shape"], json({10, 7, 3}));
}

TEST(SweepDriver, OneAndTwoThreadsGiveByteIdenticalFiles) {
  const std::string one = FreshDir("t1");
  const std::string two = FreshDir("t2");
  EXPECT_EQ(RunSweep(ToyOptions(one, 1)).threads, 1);
  EXPECT_EQ(RunSweep(ToyOptions(two, 2)).threads, 2);
  const Files a = ReadResults(one);
  const Files b = ReadResults(two);
  ASSERT_GT(a.csv.size(), 1000u);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.json, b.json);
}

/// Writes a partial file as a killed run leaves it: a random subset of the
/// finished rows in completion (random) order, and a torn fragment of one more.
void WriteKilledPartial(const std::string& dir, const SweepTable& full, size_t keep, size_t seed) {
  std::filesystem::create_directories(dir);
  std::vector<size_t> order(full.rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  std::string text = PartialResultsHeader(full.study_id, full.shard, full.total_points, full.metrics);
  for (size_t i = 0; i < keep; ++i) text += PartialResultsRow(full.rows[order[i]].point, full.rows[order[i]].metrics);
  const std::string torn = PartialResultsRow(full.rows[order[keep]].point, full.rows[order[keep]].metrics);
  text += torn.substr(0, torn.size() / 2);
  std::ofstream(dir + "/results.partial.csv", std::ios::binary) << text;
}

TEST(SweepDriver, KilledAndResumedEqualsUninterrupted) {
  const std::string full_dir = FreshDir("full");
  const SweepResult full = RunSweep(ToyOptions(full_dir, 2));
  const Files expected = ReadResults(full_dir);

  for (size_t keep : {size_t{0}, size_t{1}, size_t{100}, size_t{209}}) {
    const std::string dir = FreshDir("resume" + std::to_string(keep));
    WriteKilledPartial(dir, full.table, keep, keep + 11);
    SweepOptions o = ToyOptions(dir, 2);
    std::atomic<size_t> calls{0};
    o.evaluate = [&](size_t p, const std::vector<json>& v) {
      ++calls;
      return Synthetic(p, v);
    };
    // Without --resume an existing partial file is an error (nothing is overwritten).
    EXPECT_THROW(RunSweep(o), InputError);
    o.resume = true;
    const SweepResult r = RunSweep(o);
    EXPECT_EQ(r.resumed_points, keep);
    EXPECT_EQ(calls.load(), full.table.rows.size() - keep);  // the torn row is evaluated again
    const Files got = ReadResults(dir);
    EXPECT_EQ(got.csv, expected.csv) << "keep " << keep;
    EXPECT_EQ(got.json, expected.json) << "keep " << keep;
    EXPECT_FALSE(std::filesystem::exists(dir + "/results.partial.csv"));
  }
}

TEST(SweepDriver, StoppedRunKeepsItsRowsAndResumes) {
  const std::string full_dir = FreshDir("full2");
  RunSweep(ToyOptions(full_dir, 1));
  const Files expected = ReadResults(full_dir);

  const std::string dir = FreshDir("stopped");
  // One thread for the first run: with two, the other thread may run far past
  // point 120 (even past 180) before the failure stops it, if the failing thread
  // is descheduled, and the second failure below would then never be reached.
  SweepOptions o = ToyOptions(dir, 1);
  o.evaluate = [](size_t p, const std::vector<json>& v) {
    if (p == 120) throw InputError("synthetic failure");
    return Synthetic(p, v);
  };
  try {
    RunSweep(o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("point 120"), std::string::npos) << message;
    EXPECT_NE(message.find("mode=a"), std::string::npos) << message;
    EXPECT_NE(message.find("synthetic failure"), std::string::npos) << message;
    EXPECT_NE(message.find("--resume"), std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/results.csv"));
  const std::string partial = ReadWholeFile(dir + "/results.partial.csv");
  ASSERT_FALSE(partial.empty());
  // Cut the file at an arbitrary byte inside its last line (a kill during a write).
  std::filesystem::resize_file(dir + "/results.partial.csv", partial.size() - 7);
  // Resumed, stopped again (at a point not reached before) and torn again, then resumed to the end.
  o.resume = true;
  o.threads = 2;
  o.evaluate = [](size_t p, const std::vector<json>& v) {
    if (p == 180) throw InputError("second failure");
    return Synthetic(p, v);
  };
  EXPECT_THROW(RunSweep(o), InputError);
  const auto size = std::filesystem::file_size(dir + "/results.partial.csv");
  EXPECT_GT(size, partial.size());
  std::filesystem::resize_file(dir + "/results.partial.csv", size - 3);
  o.evaluate = Synthetic;
  o.threads = 1;
  const SweepResult r = RunSweep(o);
  EXPECT_GT(r.resumed_points, 120u);
  EXPECT_LT(r.resumed_points, 210u);
  const Files got = ReadResults(dir);
  EXPECT_EQ(got.csv, expected.csv);
  EXPECT_EQ(got.json, expected.json);
}

TEST(SweepDriver, ResumeRejectsAnotherRunsPartialFile) {
  const std::string full_dir = FreshDir("full3");
  const SweepResult full = RunSweep(ToyOptions(full_dir, 2));
  const std::string dir = FreshDir("other");
  WriteKilledPartial(dir, full.table, 20, 1);
  SweepOptions o = ToyOptions(dir, 1);
  o.resume = true;
  o.study_id = StudyIdentity(json{{"toy", 2}});
  try {
    RunSweep(o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another run"), std::string::npos) << e.what();
  }
  o = ToyOptions(dir, 1);
  o.resume = true;
  o.shard = SweepShard{1, 2};
  EXPECT_THROW(RunSweep(o), InputError);
  // A malformed complete line names the file and line.
  std::ofstream(dir + "/results.partial.csv", std::ios::app) << "\n5,1,2,zz\n";
  o = ToyOptions(dir, 1);
  o.resume = true;
  try {
    RunSweep(o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("results.partial.csv: line"), std::string::npos) << message;
  }
}

TEST(SweepPartial, ReaderRejectsDuplicatesAndForeignPoints) {
  const std::string dir = FreshDir("partial");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/results.partial.csv";
  const std::vector<SweepMetric> metrics = {{"a", SweepMetricKind::kReal}};
  const SweepShard shard{1, 2};
  const std::string header = PartialResultsHeader("id", shard, 10, metrics);
  const auto read_with = [&](const std::string& body) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << header << body;
    return ReadPartialResults(path, header, shard, 10, 1);
  };
  EXPECT_EQ(read_with("1,0.5\n3,nan\n").size(), 2u);
  EXPECT_TRUE(std::isnan(read_with("1,0.5\n3,nan\n").at(3)[0]));
  EXPECT_EQ(read_with("1,0.5\n3,0.2").size(), 1u);        // torn last line dropped ...
  EXPECT_EQ(ReadWholeFile(path), header + "1,0.5\n");     // ... and cut off the file
  EXPECT_THROW(read_with("1,0.5\n1,0.5\n"), InputError);  // twice
  EXPECT_THROW(read_with("2,0.5\n"), InputError);         // not in shard 1/2
  EXPECT_THROW(read_with("11,0.5\n"), InputError);        // beyond the space
  EXPECT_THROW(read_with("1,0.5,7\n"), InputError);       // column count
  EXPECT_THROW(read_with("x,0.5\n"), InputError);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << header.substr(0, 12);  // torn header
  EXPECT_TRUE(ReadPartialResults(path, header, shard, 10, 1).empty());
  EXPECT_EQ(ReadWholeFile(path), header);
}

// The one check of a row a run did not compute here (issue 29): what the metrics imply of each
// other. W_out = 3.5 J, E_in = 13.7 J: efficiency E5 = 3.5 / 13.7 = 0.25547445255474455.
TEST(SweepPartial, ResumedRowsAreCheckedAgainstTheirOwnEnergies) {
  const std::string dir = FreshDir("partial_energy");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/results.partial.csv";
  const std::vector<SweepMetric> metrics = {
      {"efficiency", SweepMetricKind::kReal},       {"IAE_rad_s", SweepMetricKind::kReal},
      {"W_out_J", SweepMetricKind::kReal},          {"E_in_J", SweepMetricKind::kReal},
      {"switches_plus", SweepMetricKind::kInteger}, {"chatter", SweepMetricKind::kBoolean}};
  const SweepShard shard{0, 1};
  const std::string header = PartialResultsHeader("id", shard, 4, metrics);
  const auto read_with = [&](const std::string& body) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << header << body;
    return ReadPartialResults(path, header, shard, 4, metrics.size(), &metrics);
  };
  const auto refused = [&](const std::string& body, const std::string& why) {
    try {
      read_with(body);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("results.partial.csv: line 4: point 1: column " + why), std::string::npos) << message;
    }
  };
  const std::string good = "0,0.25547445255474455,0.03,3.5,13.7,2,0\n";
  EXPECT_EQ(read_with(good + "1,nan,0.03,0,0,0,0\n").size(), 2u);     // E_in = 0: efficiency undefined
  EXPECT_EQ(read_with(good + "1,-0.1,0.03,-1,10,1,1\n").size(), 2u);  // negative work: -1 / 10
  refused(good + "1,12.5,0.03,3.5,13.7,2,0\n", "efficiency: 12.5 is not W_out_J / E_in_J");
  refused(good + "1,nan,0.03,3.5,13.7,2,0\n", "efficiency: nan is not W_out_J / E_in_J");
  refused(good + "1,0.3,0.03,0,0,2,0\n", "efficiency: expected nan (undefined) where E_in_J = 0");
  refused(good + "1,0.25547445255474455,-0.03,3.5,13.7,2,0\n", "IAE_rad_s: expected >= 0");
  refused(good + "1,0.25547445255474455,0.03,3.5,13.7,2.5,0\n", "switches_plus: expected a whole number");
  refused(good + "1,0.25547445255474455,0.03,3.5,13.7,2,2\n", "chatter: expected a boolean");
  refused(good + "1,0.25547445255474455,0.03,3.5,nan,2,0\n", "E_in_J: expected a finite energy");
  // The same row check on a merged table's row (MetricRowProblem directly).
  EXPECT_EQ(MetricRowProblem(metrics, {3.5 / 13.7, 0.03, 3.5, 13.7, 2, 0}), "");
  EXPECT_NE(MetricRowProblem(metrics, {3.5 / 13.7 * (1 + 1e-9), 0.03, 3.5, 13.7, 2, 0}), "");
}

TEST(SweepShards, MergedShardsEqualASingleRunByteForByte) {
  const std::string single = FreshDir("single");
  RunSweep(ToyOptions(single, 2));
  const Files expected = ReadResults(single);
  std::vector<SweepTable> parts;
  std::vector<std::string> names;
  std::string dirs;
  for (int k : {2, 0, 1}) {  // any order
    const std::string dir = FreshDir("shard" + std::to_string(k));
    SweepOptions o = ToyOptions(dir, 1 + k % 2);
    o.shard = SweepShard{k, 3};
    const SweepResult r = RunSweep(o);
    EXPECT_EQ(r.shard_points, 70u);
    ASSERT_EQ(r.table.rows.size(), 70u);
    for (const SweepRow& row : r.table.rows) EXPECT_EQ(row.point % 3, static_cast<size_t>(k));
    parts.push_back(ReadSweepTable(dir));
    names.push_back(dir);
    dirs += " '" + dir + "'";
  }
  const SweepTable merged = MergeSweepTables(parts, names);
  EXPECT_EQ(SweepTableCsv(merged), expected.csv);
  EXPECT_EQ(SweepTableJson(merged).dump(1) + "\n", expected.json);

  // The command line does the same.
  const std::string out = FreshDir("merged");
  const auto r = testing::RunFamvr("merge" + dirs + " --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadResults(out).csv, expected.csv);
  nlohmann::json merged_json = nlohmann::json::parse(ReadResults(out).json);
  merged_json.erase("provenance");  // the merge's own record; the table itself is byte for byte the same
  EXPECT_EQ(merged_json.dump(1) + "\n", expected.json);
  EXPECT_NE(r.err.find("210 points"), std::string::npos) << r.err;

  // A missing shard, a duplicated one, another study: clear errors, exit 2.
  const auto missing = testing::RunFamvr("merge '" + names[0] + "' '" + names[1] + "' --out '" + out + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("shards not given: 1/3"), std::string::npos) << missing.err;
  const auto twice = testing::RunFamvr("merge" + dirs + " '" + names[0] + "' --out '" + out + "'");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("is in both"), std::string::npos) << twice.err;
  std::vector<SweepTable> duplicated = parts;
  duplicated.push_back(parts[0]);
  EXPECT_THROW(MergeSweepTables(duplicated, {names[0], names[1], names[2], names[0]}), InputError);
  std::vector<SweepTable> foreign = parts;
  foreign[1].study_id = "fnv1a64:0000000000000000";
  EXPECT_THROW(MergeSweepTables(foreign, names), InputError);
  const std::string empty = FreshDir("nothing");
  std::filesystem::create_directories(empty);
  const auto none = testing::RunFamvr("merge '" + empty + "' --out '" + out + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("results.json"), std::string::npos) << none.err;
  const auto into_input = testing::RunFamvr("merge" + dirs + " --out '" + names[0] + "'");
  EXPECT_EQ(into_input.exit_code, 2);
}

TEST(SweepDriver, StreamedWindowsWithoutJsonRowsWriteTheSameTable) {
  // Issue 33: rows leave a small reorder window in point order, the table is not kept, and
  // results.json without rows is the summary: results.csv is the table of a run that kept it.
  const std::string full_dir = FreshDir("keep");
  const SweepResult full = RunSweep(ToyOptions(full_dir, 1));
  const Files expected = ReadResults(full_dir);
  for (int threads : {2}) {
    const std::string dir = FreshDir("stream" + std::to_string(threads));
    SweepOptions o = ToyOptions(dir, threads);
    o.window_points = 16;
    o.keep_rows = false;
    o.json_rows = SweepJsonRows::kNo;
    const SweepResult r = RunSweep(o);
    EXPECT_TRUE(r.table.rows.empty());
    EXPECT_EQ(r.steps, full.steps);
    EXPECT_EQ(ReadWholeFile(dir + "/results.csv"), expected.csv) << threads;
    const json j = json::parse(ReadWholeFile(dir + "/results.json"));
    EXPECT_FALSE(j.contains("rows"));
    EXPECT_EQ(j[kRowsFileKey], "results.csv");
    EXPECT_EQ(j["space"]["points"], 210);
    EXPECT_TRUE(ReadSweepTable(dir).rows_in_csv);
  }
  // Killed and resumed through windows of 5: resumed rows interleave with evaluated ones.
  const std::string dir = FreshDir("stream_resume");
  WriteKilledPartial(dir, full.table, 100, 5);
  SweepOptions o = ToyOptions(dir, 2);
  o.window_points = 5;
  o.resume = true;
  EXPECT_EQ(RunSweep(o).resumed_points, 100u);
  EXPECT_EQ(ReadResults(dir).csv, expected.csv);
  EXPECT_EQ(ReadResults(dir).json, expected.json);
}

TEST(SweepShards, ShardsWithoutJsonRowsMergeLineByLine) {
  const std::string single = FreshDir("single_csv");
  RunSweep(ToyOptions(single, 1));
  const std::string expected = ReadWholeFile(single + "/results.csv");
  std::vector<SweepTable> parts;
  std::vector<std::string> names;
  std::string dirs;
  for (int k : {1, 0, 2}) {
    const std::string dir = FreshDir("csvshard" + std::to_string(k));
    SweepOptions o = ToyOptions(dir, 1);
    o.shard = SweepShard{k, 3};
    o.json_rows = SweepJsonRows::kNo;
    RunSweep(o);
    parts.push_back(ReadSweepTable(dir));
    names.push_back(dir);
    dirs += " '" + dir + "'";
  }
  std::ostringstream csv;
  const SweepTable head = MergeSweepCsvParts(parts, names, csv);
  EXPECT_EQ(csv.str(), expected);
  EXPECT_EQ(head.total_points, 210u);
  const std::string out = FreshDir("csvmerged");
  const auto r = testing::RunFamvr("merge" + dirs + " --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadWholeFile(out + "/results.csv"), expected);
  EXPECT_EQ(json::parse(ReadWholeFile(out + "/results.json"))["shard"]["count"], 1);
  // A shard missing, and an edited row (efficiency no longer W_out / E_in): refused, named.
  std::ostringstream sink;
  EXPECT_THROW(MergeSweepCsvParts({parts[0], parts[1]}, {names[0], names[1]}, sink), InputError);
  std::string text = ReadWholeFile(names[1] + "/results.csv");  // shard 0/3
  const size_t second_line = text.find('\n') + 1;
  const size_t efficiency_at = text.find(',', text.find(',', text.find(',', second_line) + 1) + 1) + 1;
  text.replace(efficiency_at, text.find(',', efficiency_at) - efficiency_at, "0.123456");
  std::ofstream(names[1] + "/results.csv", std::ios::binary) << text;
  try {
    MergeSweepCsvParts(parts, names, sink);
    ADD_FAILURE() << "an edited row merged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(names[1] + "/results.csv:2 (point 0): column efficiency"), std::string::npos)
        << e.what();
  }
}

TEST(SweepShards, ShardTextIsValidated) {
  const SweepShard s = ParseSweepShard("1/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_TRUE(s.Contains(5));
  EXPECT_FALSE(s.Contains(6));
  for (const char* bad : {"3/3", "4/3", "0/0", "-1/4", "1", "a/b", "1/4x", "/4", "1/"}) {
    try {
      ParseSweepShard(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--shard ") + bad), std::string::npos) << e.what();
    }
  }
  try {
    ParseSweepShard("3/3");
    ADD_FAILURE() << "3/3 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("K must be < M"), std::string::npos) << e.what();
  }
}

TEST(SweepDriver, NonFiniteMetricsAreWrittenAsNan) {
  const std::string dir = FreshDir("nan");
  SweepOptions o = ToyOptions(dir, 2);
  o.evaluate = [](size_t p, const std::vector<json>& v) {
    std::vector<double> m = Synthetic(p, v);
    m[0] = p % 2 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::quiet_NaN();
    m[2] = m[0];  // W_out_J too: an efficiency W_out / E_in that is not finite (the row check, E5)
    return m;
  };
  RunSweep(o);
  const std::string csv = ReadWholeFile(dir + "/results.csv");
  EXPECT_EQ(csv.find("inf"), std::string::npos);
  EXPECT_EQ(csv.find("-nan"), std::string::npos);
  EXPECT_NE(csv.find(",nan,"), std::string::npos);
  EXPECT_TRUE(json::parse(ReadWholeFile(dir + "/results.json"))["rows"][0]["efficiency"].is_null());
  EXPECT_TRUE(std::isnan(ReadSweepTable(dir).rows[1].metrics[0]));
}

TEST(SweepDriver, CsvQuotesTextWithSeparators) {
  const std::string dir = FreshDir("quote");
  SweepOptions o = ToyOptions(dir, 1);
  o.space = ParseSweepSpace(json::parse(R"({"points": [{"label": "a,b"}, {"label": "say \"hi\""}]})"), "q.json", {});
  o.evaluate = [](size_t p, const std::vector<json>&) { return std::vector<double>(kMetrics.size(), p + 0.5); };
  RunSweep(o);
  const std::string csv = ReadWholeFile(dir + "/results.csv");
  EXPECT_NE(csv.find("\n\"a,b\",0.5,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n\"say \"\"hi\"\"\",1.5,"), std::string::npos) << csv;
}

/// A table exercising every kind of cell: fields sorting before and after "point",
/// text needing JSON escapes, NaN, booleans, integers, and a provenance with its own "rows".
SweepTable StreamingTable(size_t rows) {
  SweepTable t;
  t.study_id = "fnv1a64:0123456789abcdef";
  t.study_file = "dir/\"quoted\" \u00e9tude.json";
  t.kind = SweepSpaceKind::kPoints;
  t.shape = {rows};
  t.total_points = 2 * rows + 1;
  t.shard = {1, 2};
  t.fields = {"A.upper", "label", "zeta.z"};
  t.metrics = {{"efficiency", SweepMetricKind::kReal},
               {"chatter", SweepMetricKind::kBoolean},
               {"steps", SweepMetricKind::kInteger},
               {"IAE_rad_s", SweepMetricKind::kReal}};
  t.provenance = {{"command", "famvr sweep --out \"x\"\n"},
                  {"nested", {{"rows", json::array()}, {"list", {1, 2.5, "t"}}, {"empty", json::object()}}}};
  for (size_t i = 0; i < rows; ++i) {
    SweepRow row;
    row.point = 2 * i + 1;
    row.values = {json(0.1 * static_cast<double>(i) + 1e-300), json(i % 2 ? "a,b \"c\"\ttab" : "\u00fcml\u00e4ut"),
                  json(static_cast<int64_t>(i) - 3)};
    row.metrics = {i % 3 == 0 ? std::numeric_limits<double>::quiet_NaN() : 1.0 / (3.0 + static_cast<double>(i)),
                   static_cast<double>(i % 2), static_cast<double>(1000 * i), std::ldexp(1.0, -40) * i};
    t.rows.push_back(std::move(row));
  }
  return t;
}

TEST(SweepResults, StreamedJsonIsTheTreeDumpByteForByte) {
  for (size_t rows : {0u, 1u, 7u}) {
    for (bool with_provenance : {false, true}) {
      SweepTable table = StreamingTable(rows);
      if (!with_provenance) table.provenance = nullptr;
      const std::string tree = SweepTableJson(table).dump(1) + "\n";  // the serialization before issue 12
      std::ostringstream streamed;
      WriteSweepTableJson(table, streamed);
      EXPECT_EQ(streamed.str(), tree) << rows << " rows, provenance " << with_provenance;
      const std::string dir = FreshDir("stream_" + std::to_string(rows) + "_" + std::to_string(with_provenance));
      WriteSweepTable(table, dir);
      EXPECT_EQ(ReadWholeFile(dir + "/results.json"), tree);
      EXPECT_EQ(ReadWholeFile(dir + "/results.csv"), SweepTableCsv(table));
      const SweepTable back = ReadSweepTable(dir);  // and it reads back
      ASSERT_EQ(back.rows.size(), rows);
      for (size_t i = 0; i < rows; ++i) EXPECT_EQ(back.rows[i].values, table.rows[i].values);
      std::filesystem::remove_all(dir);
    }
  }
}

TEST(SweepResults, StreamedCsvHasOneLinePerRow) {
  SweepTable table = StreamingTable(2);
  std::ostringstream csv;
  WriteSweepTableCsv(table, csv);
  EXPECT_EQ(csv.str(),
            "A.upper,label,zeta.z,efficiency,chatter,steps,IAE_rad_s\n"
            "1e-300,\u00fcml\u00e4ut,-3,nan,0,0,0\n"
            "0.1,\"a,b \"\"c\"\"\ttab\",-2,0.25,1,1000,9.094947017729282e-13\n");
}

TEST(Progress, PrintsDoneTotalRateAndEta) {
  std::ostringstream out;
  ProgressReporter::Options options;
  options.label = "sweep";
  options.first_line_after_s = 0.0;
  options.line_interval_s = 0.0;
  ProgressReporter progress(10, options, out);
  for (int i = 0; i < 3; ++i) progress.Advance();
  progress.Finish();
  const std::string text = out.str();
  EXPECT_NE(text.find("sweep: 1/10 points (10.0 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("sweep: 3/10 points (30.0 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("ETA"), std::string::npos) << text;
  EXPECT_NE(text.find("/s"), std::string::npos) << text;
  EXPECT_NE(text.find("done in"), std::string::npos) << text;

  std::ostringstream quiet;
  ProgressReporter fast(10, ProgressReporter::Options{}, quiet);  // a short run into a file: nothing
  fast.Advance(10);
  fast.Finish();
  EXPECT_EQ(quiet.str(), "");

  std::ostringstream terminal;
  options.terminal = true;
  ProgressReporter tty(4, options, terminal);
  tty.Advance();
  tty.Finish();
  EXPECT_EQ(terminal.str().front(), '\r');
  EXPECT_EQ(terminal.str().back(), '\n');
  EXPECT_EQ(ProgressReporter::DurationText(75), "1 min 15 s");
  EXPECT_EQ(ProgressReporter::DurationText(7500), "2 h 05 min");
}

}  // namespace
}  // namespace famvr
