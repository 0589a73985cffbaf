// Sweep spaces (issue 6): dotted field paths, grid order and spacing, the Latin
// hypercube's stratification and determinism, explicit points, and an error
// naming the space field and its value for every malformed space.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "base/input_error.h"
#include "studies/io/json_path.h"
#include "studies/sweep/sweep_space.h"

namespace famvr {
namespace {

using nlohmann::json;

TEST(JsonPath, GetsAndSetsNestedFields) {
  json study = {{"scheme", "batch"}, {"trajectory", {{"duration_s", 20.0}}}};
  EXPECT_EQ(GetJsonPath(study, "trajectory.duration_s"), 20.0);
  EXPECT_EQ(GetJsonPath(study, "scheme"), "batch");
  SetJsonPath(study, "trajectory.duration_s", 0.5);
  SetJsonPath(study, "controller.c_SF", 1.1);  // creates the missing object
  EXPECT_EQ(study["trajectory"]["duration_s"], 0.5);
  EXPECT_EQ(study["controller"]["c_SF"], 1.1);
  EXPECT_EQ(FindJsonPath(study, "controller.KP"), nullptr);
  EXPECT_EQ(FindJsonPath(study, "scheme.x"), nullptr);
  ASSERT_NE(FindJsonPath(study, "controller.c_SF"), nullptr);
}

void ExpectInputError(const std::function<void()>& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message << " / " << part;
  }
}

TEST(JsonPath, ErrorsNameThePath) {
  json study = {{"trajectory", {{"duration_s", 20.0}}}};
  ExpectInputError([&] { GetJsonPath(study, "trajectory.range_deg"); }, {"trajectory.range_deg", "missing"});
  ExpectInputError([&] { GetJsonPath(study, "trajectory.duration_s.x"); }, {"trajectory.duration_s", "not an object"});
  ExpectInputError([&] { SetJsonPath(study, "trajectory.duration_s.x", 1); },
                   {"trajectory.duration_s", "not an object"});
  ExpectInputError([&] { SetJsonPath(study, "a..b", 1); }, {"a..b", "empty segment"});
  ExpectInputError([&] { SplitJsonPath(".a"); }, {".a"});
  ExpectInputError([&] { SplitJsonPath(""); }, {"empty"});
}

json Fig11LikeSpace() {
  return json::parse(R"({"grid": [
      {"field": "trajectory.duration_s", "from": 0.1, "to": 10, "count": 25, "spacing": "log"},
      {"field": "trajectory.range_deg", "from": 10, "to": 40, "count": 16},
      {"field": "scheme", "values": ["batch", "orderly", "semu"]}]})");
}

TEST(SweepSpace, GridIsRowMajorWithTheFirstDimensionSlowest) {
  const SweepSpace space = ParseSweepSpace(Fig11LikeSpace(), "s.json", {});
  EXPECT_EQ(space.kind, SweepSpaceKind::kGrid);
  ASSERT_EQ(space.size(), 25u * 16u * 3u);
  EXPECT_EQ(space.shape, (std::vector<size_t>{25, 16, 3}));
  EXPECT_EQ(space.fields, (std::vector<std::string>{"trajectory.duration_s", "trajectory.range_deg", "scheme"}));
  for (size_t i = 0; i < 25; ++i) {
    for (size_t j = 0; j < 16; ++j) {
      for (size_t k = 0; k < 3; ++k) {
        const auto& p = space.points[(i * 16 + j) * 3 + k];
        EXPECT_DOUBLE_EQ(p[0].get<double>(), std::pow(10.0, -1.0 + static_cast<double>(i) / 12.0));
        EXPECT_DOUBLE_EQ(p[1].get<double>(), 10.0 + 2.0 * j);
        EXPECT_EQ(p[2], (std::array<const char*, 3>{"batch", "orderly", "semu"}[k]));
      }
    }
  }
  // Ends exact, the decade in the middle exact.
  EXPECT_EQ(space.points.front()[0].get<double>(), 0.1);
  EXPECT_EQ(space.points.back()[0].get<double>(), 10.0);
  EXPECT_EQ(space.points[12 * 48][0].get<double>(), 1.0);
  EXPECT_EQ(space.points.back()[1].get<double>(), 40.0);
}

TEST(SweepSpace, SpacingIsEqualInValueOrInLog) {
  const std::vector<double> lin = LinearSpacedValues(0.1, 0.3, 3);
  EXPECT_EQ(lin.front(), 0.1);
  EXPECT_EQ(lin.back(), 0.3);  // exact, although 0.1 + 0.2 != 0.3
  EXPECT_NEAR(lin[1], 0.2, 1e-17);
  const std::vector<double> log = LogSpacedValues(2.0, 2000.0, 7);
  for (size_t i = 1; i < log.size(); ++i) EXPECT_NEAR(log[i] / log[i - 1], std::sqrt(10.0), 1e-12);
  EXPECT_EQ(log.back(), 2000.0);
  const std::vector<double> descending = LinearSpacedValues(5.0, 1.0, 5);
  EXPECT_EQ(descending, (std::vector<double>{5, 4, 3, 2, 1}));
}

TEST(SweepSpace, StandardMersenneTwisterAnchor) {
  // The C++ standard ([rand.predef]) fixes the 10000th output of a default-constructed
  // mt19937_64; the hypercube depends only on this raw output, so it is the same everywhere.
  std::mt19937_64 rng;
  rng.discard(9999);
  EXPECT_EQ(rng(), 9981545732273789042ull);
}

TEST(SweepSpace, LatinHypercubeHasOneSampleInEveryStratum) {
  for (int samples : {1, 2, 7, 50}) {
    const auto unit = LatinHypercubeUnitSamples(samples, 3, 42);
    ASSERT_EQ(unit.size(), static_cast<size_t>(samples));
    for (int d = 0; d < 3; ++d) {
      std::set<int> strata;
      for (int i = 0; i < samples; ++i) {
        const double u = unit[i][d];
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        strata.insert(static_cast<int>(std::floor(u * samples)));
      }
      EXPECT_EQ(strata.size(), static_cast<size_t>(samples)) << "samples " << samples << " dim " << d;
    }
  }
  // Deterministic from the seed; another seed gives another design.
  EXPECT_EQ(LatinHypercubeUnitSamples(20, 2, 7), LatinHypercubeUnitSamples(20, 2, 7));
  EXPECT_NE(LatinHypercubeUnitSamples(20, 2, 7), LatinHypercubeUnitSamples(20, 2, 8));
  // The dimensions are shuffled independently.
  const auto unit = LatinHypercubeUnitSamples(20, 2, 7);
  bool differ = false;
  for (int i = 0; i < 20; ++i) differ = differ || std::floor(unit[i][0] * 20) != std::floor(unit[i][1] * 20);
  EXPECT_TRUE(differ);
}

TEST(SweepSpace, LatinHypercubeMapsToTheRanges) {
  const json space = json::parse(R"({"lhs": {"samples": 40, "seed": 3, "ranges": [
      {"field": "controller.c_SF", "from": 1.0, "to": 1.3},
      {"field": "trajectory.duration_s", "from": 0.1, "to": 10, "spacing": "log"}]}})");
  const SweepSpace s = ParseSweepSpace(space, "s.json", {});
  EXPECT_EQ(s.kind, SweepSpaceKind::kLatinHypercube);
  ASSERT_EQ(s.size(), 40u);
  const auto unit = LatinHypercubeUnitSamples(40, 2, 3);
  std::set<int> decades;
  for (size_t i = 0; i < 40; ++i) {
    const double c = s.points[i][0].get<double>();
    const double t = s.points[i][1].get<double>();
    EXPECT_NEAR(c, 1.0 + 0.3 * unit[i][0], 1e-15);
    EXPECT_NEAR(std::log10(t), -1.0 + 2.0 * unit[i][1], 1e-14);
    EXPECT_GE(t, 0.1);
    EXPECT_LT(t, 10.0);
    decades.insert(static_cast<int>(std::floor(std::log10(t))));
  }
  EXPECT_EQ(decades, (std::set<int>{-1, 0}));  // log strata: 20 samples in each decade
  EXPECT_EQ(ParseSweepSpace(space, "s.json", {}).points, s.points);
}

TEST(SweepSpace, ExplicitPointsKeepTheirOrder) {
  const json space = json::parse(R"({"points": [
      {"scheme": "orderly", "controller.c_SF": 1.1},
      {"scheme": "batch", "controller.c_SF": 1.0},
      {"scheme": "semu", "controller.c_SF": 1.2}]})");
  const SweepSpace s = ParseSweepSpace(space, "s.json", {});
  EXPECT_EQ(s.fields, (std::vector<std::string>{"controller.c_SF", "scheme"}));  // alphabetical
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.points[0][1], "orderly");
  EXPECT_EQ(s.points[1][1], "batch");
  EXPECT_EQ(s.points[2][0], 1.2);
}

TEST(SweepSpace, CheckSeesEveryListedValueAndTheRangeEnds) {
  std::vector<std::pair<std::string, json>> seen;
  ParseSweepSpace(Fig11LikeSpace(), "s.json", [&](const std::string& f, const json& v) { seen.emplace_back(f, v); });
  const std::vector<std::pair<std::string, json>> expected = {{"trajectory.duration_s", 0.1},
                                                              {"trajectory.duration_s", 10.0},
                                                              {"trajectory.range_deg", 10.0},
                                                              {"trajectory.range_deg", 40.0},
                                                              {"scheme", "batch"},
                                                              {"scheme", "orderly"},
                                                              {"scheme", "semu"}};
  EXPECT_EQ(seen, expected);
}

/// A study checker like the sweep command's: known fields, durations > 0, schemes by name.
void ToyCheck(const std::string& field, const json& value) {
  if (field == "trajectory.duration_s" || field == "trajectory.range_deg") {
    if (!value.is_number() || !(value.get<double>() > 0)) {
      throw InputError("study.json: field \"" + field + "\": must be > 0, got " + value.dump());
    }
    return;
  }
  if (field == "scheme") {
    if (value != "batch" && value != "orderly" && value != "semu") {
      throw InputError("study.json: field \"scheme\": unknown scheme " + value.dump());
    }
    return;
  }
  throw InputError("study.json: field \"" + field + "\": unknown field");
}

void ExpectSpaceError(const std::function<void(json&)>& edit, std::initializer_list<std::string> parts,
                      json base = Fig11LikeSpace()) {
  edit(base);
  ExpectInputError([&] { ParseSweepSpace(base, "study.json", ToyCheck); }, parts);
  ExpectInputError([&] { ParseSweepSpace(base, "study.json", ToyCheck); }, {"study.json"});
}

TEST(SweepSpace, EveryMalformedSpaceNamesTheFieldAndValue) {
  // Unknown field (found by the caller's check).
  ExpectSpaceError([](json& s) { s["grid"][1]["field"] = "trajectory.rnage_deg"; },
                   {"space.grid[1]", "trajectory.rnage_deg", "unknown field", "study.json"});
  // count < 1, count not an integer.
  ExpectSpaceError([](json& s) { s["grid"][1]["count"] = 0; }, {"space.grid[1].count", "0"});
  ExpectSpaceError([](json& s) { s["grid"][1]["count"] = -3; }, {"space.grid[1].count", "-3"});
  ExpectSpaceError([](json& s) { s["grid"][1]["count"] = 2.5; }, {"space.grid[1].count", "integer", "2.5"});
  ExpectSpaceError([](json& s) { s["grid"][1]["count"] = 1; }, {"space.grid[1].count", "from == to"});
  // Log spacing over non-positive values.
  ExpectSpaceError([](json& s) { s["grid"][0]["from"] = 0; }, {"space.grid[0].from", "log", "0"});
  ExpectSpaceError([](json& s) { s["grid"][0]["to"] = -10; }, {"space.grid[0].to", "log", "-10"});
  ExpectSpaceError([](json& s) { s["grid"][0]["spacing"] = "cubic"; }, {"space.grid[0].spacing", "cubic"});
  // Empty values list, values of the wrong type, values the study rejects.
  ExpectSpaceError([](json& s) { s["grid"][2]["values"] = json::array(); }, {"space.grid[2].values", "[]"});
  ExpectSpaceError([](json& s) { s["grid"][2]["values"] = "batch"; }, {"space.grid[2].values", "array", "batch"});
  ExpectSpaceError([](json& s) { s["grid"][2]["values"][1] = {{"a", 1}}; }, {"space.grid[2].values[1]", "{\"a\":1}"});
  ExpectSpaceError([](json& s) { s["grid"][2]["values"][2] = "sem"; },
                   {"space.grid[2].values[2]", "\"sem\"", "unknown scheme"});
  ExpectSpaceError([](json& s) { s["grid"][1]["from"] = -10; }, {"space.grid[1].from", "-10", "must be > 0"});
  // Range fields: missing, NaN-like strings, unknown keys, both forms.
  ExpectSpaceError([](json& s) { s["grid"][1].erase("to"); }, {"space.grid[1].to", "missing"});
  ExpectSpaceError([](json& s) { s["grid"][1]["to"] = "40 deg"; }, {"space.grid[1].to", "number", "40 deg"});
  ExpectSpaceError([](json& s) { s["grid"][1]["step"] = 2; }, {"space.grid[1].step", "unknown field"});
  ExpectSpaceError([](json& s) { s["grid"][2]["count"] = 3; }, {"space.grid[2].count", "unknown field"});
  ExpectSpaceError([](json& s) { s["grid"][2].erase("values"); }, {"space.grid[2].values", "missing"});
  // Field paths.
  ExpectSpaceError([](json& s) { s["grid"][2]["field"] = "trajectory.duration_s"; },
                   {"space.grid[2].field", "trajectory.duration_s", "twice"});
  ExpectSpaceError([](json& s) { s["grid"][0]["field"] = "trajectory..duration_s"; },
                   {"space.grid[0].field", "trajectory..duration_s"});
  ExpectSpaceError([](json& s) { s["grid"][0]["field"] = "space.grid"; }, {"space.grid[0].field", "space itself"});
  ExpectSpaceError([](json& s) { s["grid"][0]["field"] = 3; }, {"space.grid[0].field", "string", "3"});
  // The space object itself.
  ExpectSpaceError([](json& s) { s["grid"] = json::array(); }, {"space.grid", "[]"});
  ExpectSpaceError([](json& s) { s["grid"][0] = 5; }, {"space.grid[0]", "object", "5"});
  ExpectSpaceError([](json& s) { s["grids"] = 1; }, {"space.grids", "unknown field"});
  ExpectSpaceError([](json& s) { s = json::object(); }, {"space", "exactly one of"});
  ExpectSpaceError([](json& s) { s["points"] = json::array({{{"scheme", "batch"}}}); }, {"space", "exactly one of"});
  ExpectSpaceError([](json& s) { s = 3; }, {"space", "object", "3"});
  ExpectSpaceError(
      [](json& s) {
        s["grid"][1]["count"] = 100000;
        s["grid"][0]["count"] = 1000;
      },
      {"space.grid[1]", "more than 10000000 points"});
}

TEST(SweepSpace, MalformedLatinHypercubesAndPointLists) {
  const json lhs = json::parse(R"({"lhs": {"samples": 10, "seed": 1, "ranges": [
      {"field": "trajectory.duration_s", "from": 0.1, "to": 10, "spacing": "log"}]}})");
  ExpectSpaceError([](json& s) { s["lhs"]["samples"] = 0; }, {"space.lhs.samples", "0"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["seed"] = -1; }, {"space.lhs.seed", "-1"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["seed"] = 1.5; }, {"space.lhs.seed", "1.5"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"].erase("seed"); }, {"space.lhs.seed", "missing"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["ranges"] = json::array(); }, {"space.lhs.ranges", "[]"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["ranges"][0]["from"] = 20; }, {"space.lhs.ranges[0].to", "> from"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["ranges"][0]["from"] = -1; }, {"space.lhs.ranges[0].from", "log", "-1"}, lhs);
  ExpectSpaceError(
      [](json& s) {
        s["lhs"]["ranges"][0]["values"] = {1, 2};
      },
      {"space.lhs.ranges[0].values", "unknown field"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["ranges"][0]["field"] = "controller.bogus"; },
                   {"space.lhs.ranges[0]", "controller.bogus", "unknown field"}, lhs);
  ExpectSpaceError([](json& s) { s["lhs"]["count"] = 3; }, {"space.lhs.count", "unknown field"}, lhs);

  const json points = json::parse(R"({"points": [{"scheme": "batch"}, {"scheme": "semu"}]})");
  ExpectSpaceError([](json& s) { s["points"] = json::array(); }, {"space.points", "[]"}, points);
  ExpectSpaceError([](json& s) { s["points"][1] = json::object(); }, {"space.points[1]", "{}"}, points);
  ExpectSpaceError([](json& s) { s["points"][1]["trajectory.duration_s"] = 2.0; },
                   {"space.points[1]", "same fields", "scheme"}, points);
  ExpectSpaceError([](json& s) { s["points"][1]["scheme"] = "fast"; }, {"space.points[1].scheme", "fast"}, points);
  ExpectSpaceError(
      [](json& s) {
        s["points"][0] = {{"arm.bogus", 1}};
      },
      {"space.points[0].arm.bogus", "unknown field"}, points);
  ExpectSpaceError([](json& s) { s["points"][0]["scheme"] = nullptr; }, {"space.points[0].scheme", "null"}, points);
}

TEST(SweepSpace, ValueTextIsRoundTrip) {
  EXPECT_EQ(SweepValueText(json(0.1)), "0.1");
  EXPECT_EQ(SweepValueText(json(10.0)), "10");
  EXPECT_EQ(SweepValueText(json(3)), "3");
  EXPECT_EQ(SweepValueText(json("semu")), "semu");
  EXPECT_EQ(SweepValueText(json(true)), "true");
  const double x = std::pow(10.0, -1.0 + 5.0 / 12.0);
  EXPECT_EQ(std::stod(SweepValueText(json(x))), x);
}

}  // namespace
}  // namespace famvr
