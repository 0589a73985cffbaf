// Designs of the unit cube (Sobol' with a random digital shift, random, LHS) and the
// Saltelli and Morris designs built on them (docs/model.md X12, X15), and design
// CSV files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>

#include "base/input_error.h"
#include "studies/sampling/design_csv.h"
#include "studies/sampling/factor_set.h"
#include "studies/sampling/morris_design.h"
#include "studies/sampling/saltelli_design.h"
#include "studies/sampling/unit_design.h"
#include "tests/support/temp_path.h"

namespace famvr {
namespace {

using nlohmann::json;

/// The 53-bit integer of a design coordinate u = k 2^-53.
uint64_t Bits53(double u) { return static_cast<uint64_t>(std::ldexp(u, 53)); }

TEST(UnitDesign, ShiftedSobolIsTheSobolSequenceXoredWithOneWordPerDimension) {
  const UnitDesign d = ShiftedSobolDesign(1024, 5, 11);
  ASSERT_EQ(d.rows, 1024u);
  for (int j = 0; j < d.columns; ++j) {
    // Point 0 is the origin, so row 0 is the shift itself and row i XOR row 0 the unshifted point:
    // Sobol' point 1 is 1/2 in every dimension, points 2 and 3 are 1/4 or 3/4.
    const uint64_t shift = Bits53(d.at(0, j));
    EXPECT_EQ(Bits53(d.at(1, j)) ^ shift, uint64_t{1} << 52);
    const uint64_t p2 = Bits53(d.at(2, j)) ^ shift;
    EXPECT_TRUE(p2 == (uint64_t{1} << 51) || p2 == (uint64_t{3} << 51)) << p2;
    for (size_t i = 0; i < d.rows; ++i) {
      ASSERT_GE(d.at(i, j), 0.0);
      ASSERT_LT(d.at(i, j), 1.0);
    }
  }
  // Two dimensions are not the same sequence: Sobol' point 2 is (3/4, 1/4, ...) and point 6 (5/8, 1/8, ...).
  EXPECT_EQ(Bits53(d.at(2, 0)) ^ Bits53(d.at(0, 0)), uint64_t{3} << 51);
  EXPECT_EQ(Bits53(d.at(2, 1)) ^ Bits53(d.at(0, 1)), uint64_t{1} << 51);
  EXPECT_EQ(Bits53(d.at(6, 0)) ^ Bits53(d.at(0, 0)), uint64_t{5} << 50);
  EXPECT_EQ(Bits53(d.at(6, 1)) ^ Bits53(d.at(0, 1)), uint64_t{1} << 50);
}

/// Points of (columns x, y) of the first 2^m rows in each elementary box 2^-a x 2^-b.
std::vector<long> BoxCounts(const UnitDesign& d, size_t points, int x, int y, int a, int b) {
  std::vector<long> counts(size_t{1} << (a + b), 0);
  for (size_t i = 0; i < points; ++i) {
    const long cx = static_cast<long>(std::floor(std::ldexp(d.at(i, x), a)));
    const long cy = static_cast<long>(std::floor(std::ldexp(d.at(i, y), b)));
    ++counts[static_cast<size_t>((cx << b) + cy)];
  }
  return counts;
}

TEST(UnitDesign, DigitallyShiftedSobolFirstPowerOfTwoRowsAreANet) {
  // X12: the first 2^m points of Sobol' dimensions 1 and 2 form a (0, m, 2)-net, and a digital
  // shift keeps it: for every split m = a + b every box [k/2^a, (k+1)/2^a) x [l/2^b, (l+1)/2^b)
  // holds exactly 2^(m - a - b) = 1 point. An additive (Cranley-Patterson) shift breaks it (it
  // moves the boxes' edges). Every single dimension is a (0, m, 1)-net: one point per 1/2^m.
  for (uint64_t seed : {1u, 7u, 12345u}) {
    const UnitDesign d = ShiftedSobolDesign(256, 4, seed);  // Saltelli's A of two factors: columns 0, 1
    for (int m : {4, 6, 8}) {
      const size_t points = size_t{1} << m;
      for (int a = 0; a <= m; ++a) {
        const std::vector<long> counts = BoxCounts(d, points, 0, 1, a, m - a);
        for (size_t box = 0; box < counts.size(); ++box) {
          ASSERT_EQ(counts[box], 1) << "seed " << seed << ", m " << m << ", a " << a << ", box " << box;
        }
      }
      for (int j = 0; j < d.columns; ++j) {
        const std::vector<long> counts = BoxCounts(d, points, j, j, m, 0);
        for (long c : counts) ASSERT_EQ(c, 1) << "dimension " << j;
      }
    }
  }
}

TEST(UnitDesign, SeedsAreReproducibleAndDistinct) {
  EXPECT_EQ(ShiftedSobolDesign(64, 3, 1).values, ShiftedSobolDesign(64, 3, 1).values);
  EXPECT_NE(ShiftedSobolDesign(64, 3, 1).values, ShiftedSobolDesign(64, 3, 2).values);
  EXPECT_EQ(RandomUnitDesign(64, 3, 1).values, RandomUnitDesign(64, 3, 1).values);
  EXPECT_NE(RandomUnitDesign(64, 3, 1).values, RandomUnitDesign(64, 3, 2).values);
  const UnitDesign r = RandomUnitDesign(20000, 2, 9);
  double sum = 0;
  for (double u : r.values) sum += u;
  EXPECT_NEAR(sum / r.values.size(), 0.5, 0.005);  // 5 standard errors (0.289 / sqrt(40000) = 0.0014)
}

TEST(UnitDesign, LatinHypercubeHasOnePointPerStratum) {
  const UnitDesign d = LatinHypercubeDesign(50, 3, 4);
  for (int j = 0; j < 3; ++j) {
    std::set<long> cells;
    for (size_t i = 0; i < d.rows; ++i) cells.insert(static_cast<long>(std::floor(d.at(i, j) * 50)));
    EXPECT_EQ(cells.size(), 50u);
  }
}

FactorSet ThreeFactors() {
  return ParseFactorSet({{"a", {{"dist", "uniform"}, {"a", 0}, {"b", 1}}},
                         {"b", {{"dist", "uniform"}, {"a", 10}, {"b", 20}}},
                         {"c", {{"dist", "discrete"}, {"values", {1, 2, 3, 4}}}}},
                        "s.json", "gsa.factors");
}

TEST(SaltelliDesign, BlocksAreAThenEachABiThenB) {
  const FactorSet f = ThreeFactors();
  const size_t n = 16;
  const UnitDesign base = SaltelliBase(n, 3, BaseSampler::kSobol, 7);
  const UnitDesign d = SaltelliDesign(f, n, BaseSampler::kSobol, 7);
  ASSERT_EQ(d.rows, n * 5);
  for (size_t j = 0; j < n; ++j) {
    const double* a = base.row(j);
    const double* b = a + 3;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(d.at(j * 5, c), a[c]);
      EXPECT_EQ(d.at(j * 5 + 4, c), b[c]);
      for (int i = 0; i < 3; ++i) EXPECT_EQ(d.at(j * 5 + 1 + i, c), c == i ? b[c] : a[c]) << j << " AB_" << i;
    }
  }
}

TEST(SaltelliDesign, SecondOrderBlocksAddEachBAiBeforeB) {
  // SALib's calc_second_order=True order: A_j, AB_1 ... AB_d, BA_1 ... BA_d, B_j (BA_i = B with
  // factor i from A); the first-order rows are those of the plain design.
  const FactorSet f = ThreeFactors();
  const size_t n = 16;
  const UnitDesign base = SaltelliBase(n, 3, BaseSampler::kSobol, 7);
  const UnitDesign d = SaltelliDesign(f, n, BaseSampler::kSobol, 7, /*second_order=*/true);
  ASSERT_EQ(d.rows, n * 8);
  EXPECT_EQ(SaltelliBlockSize(3, true), 8u);
  for (size_t j = 0; j < n; ++j) {
    const double* a = base.row(j);
    const double* b = a + 3;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(d.at(j * 8, c), a[c]);
      EXPECT_EQ(d.at(j * 8 + 7, c), b[c]);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(d.at(j * 8 + 1 + i, c), c == i ? b[c] : a[c]) << j << " AB_" << i;
        EXPECT_EQ(d.at(j * 8 + 4 + i, c), c == i ? a[c] : b[c]) << j << " BA_" << i;
      }
    }
  }
}

TEST(MorrisDesign, EachMoveChangesOneFactorByDeltaOnTheGrid) {
  const FactorSet f = ThreeFactors();
  const int levels = 6, r = 30;
  const double delta = MorrisDelta(levels);
  EXPECT_DOUBLE_EQ(delta, 0.6);
  const UnitDesign d = MorrisDesign(f, r, levels, 3);
  ASSERT_EQ(d.rows, static_cast<size_t>(r) * 4);
  std::vector<int> level_count(levels, 0);
  for (int t = 0; t < r; ++t) {
    std::set<int> moved;
    for (int m = 0; m < 4; ++m) {
      for (int c = 0; c < 3; ++c) {
        const double u = d.at(t * 4 + m, c);
        const double k = u * (levels - 1);
        EXPECT_NEAR(k, std::round(k), 1e-12);  // on the grid
        if (m == 0) ++level_count[static_cast<int>(std::round(k))];
      }
      if (m == 0) continue;
      int changed = 0;
      for (int c = 0; c < 3; ++c) {
        const double step = d.at(t * 4 + m, c) - d.at(t * 4 + m - 1, c);
        if (step != 0.0) {
          ++changed;
          EXPECT_NEAR(std::fabs(step), delta, 1e-12);
          moved.insert(c);
        }
      }
      EXPECT_EQ(changed, 1);
    }
    EXPECT_EQ(moved.size(), 3u);  // every factor moves once
  }
  for (int k = 0; k < levels; ++k) EXPECT_GT(level_count[k], 0) << "level " << k << " never used";
}

TEST(DesignCsv, RoundTripsBitForBitAndNamesBadCells) {
  DesignTable t;
  t.fields = {"controller.s_eps", "scheme", "arm.M_ext_kg"};
  t.rows = {{0.1 + 0.2, "batch", 1e-300}, {1.0 / 3.0, "orderly", 0.25}};
  const DesignTable back = ParseDesignCsv(DesignCsv(t), "d.csv");
  EXPECT_EQ(back.fields, t.fields);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[0][0].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back.rows[1][0].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(back.rows[1][1], "orderly");
  const auto error = [](const std::string& text) {
    try {
      ParseDesignCsv(text, "d.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("a,b\n1,2\n3\n").find("d.csv:3: expected 2 cells"), std::string::npos);
  EXPECT_NE(error("a,b\n1,\n").find("d.csv:2, column \"b\": empty cell"), std::string::npos);
  EXPECT_NE(error("a,b\n1,nan\n").find("column \"b\": expected a finite number"), std::string::npos);
  EXPECT_NE(error("a,a\n1,2\n").find("appears twice"), std::string::npos);
  EXPECT_NE(error("a,b\n").find("no rows"), std::string::npos);
  EXPECT_TRUE(std::isnan(ParseDesignCsv("y\nnan\n", "r.csv", true).rows[0][0].get<double>()));
}

TEST(DesignCsv, TextCellsAreQuotedAndReadBack) {
  // Text values with separators, quotes, line breaks, edge blanks and a leading '#' (the
  // writer refused them before it quoted).
  DesignTable t;
  t.fields = {"run", "controller.s_eps", "note"};
  t.rows = {{"lift, slow", 0.5, "say \"hi\""}, {"#2", 1.0 / 3.0, "two\nlines"}, {" padded ", -2.0, "plain"}};
  const std::string text = DesignCsv(t);
  EXPECT_EQ(text,
            "run,controller.s_eps,note\n"
            "\"lift, slow\",0.5,\"say \"\"hi\"\"\"\n"
            "\"#2\",0.3333333333333333,\"two\nlines\"\n"
            "\" padded \",-2,plain\n");
  const DesignTable back = ParseDesignCsv(text, "d.csv");
  EXPECT_EQ(back.fields, t.fields);
  EXPECT_EQ(back.rows, t.rows);
  t.rows = {{"", 1.0, "x"}};
  EXPECT_THROW(DesignCsv(t), std::invalid_argument);  // would read back as a missing cell
}

TEST(DesignCsv, ReadsAQuotedTableFromAFileAsGsaAnalyzeDoes) {
  // A results table as spreadsheets and pandas write it: BOM, CRLF, every cell quoted (numbers
  // too), a quoted comma, doubled quotes and a line break in a text cell, blanks around cells.
  const std::string path = testing::UniqueTempPath("design_", "quoted.csv");
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBF"
                                           "\"run\",\"x1\",\"y\"\r\n"
                                           "\"batch, fast\",\"0.25\",\"1e-3\"\r\n"
                                           "# a comment\r\n"
                                           "  \"say \"\"x\"\"\r\nsecond line\"  , 0.5 ,nan\r\n"
                                           "orderly,true,-inf\r\n";
  const DesignTable d = ReadDesignCsv(path, /*allow_nonfinite=*/true);
  EXPECT_EQ(d.fields, (std::vector<std::string>{"run", "x1", "y"}));
  ASSERT_EQ(d.rows.size(), 3u);
  EXPECT_EQ(d.rows[0][0], "batch, fast");
  EXPECT_EQ(d.rows[0][1].get<double>(), 0.25);  // a quoted number is a number
  EXPECT_EQ(d.rows[0][2].get<double>(), 1e-3);
  EXPECT_EQ(d.rows[1][0], "say \"x\"\r\nsecond line");
  EXPECT_EQ(d.rows[1][1].get<double>(), 0.5);
  EXPECT_TRUE(std::isnan(d.rows[1][2].get<double>()));
  EXPECT_EQ(d.rows[2][1], true);
  EXPECT_EQ(d.rows[2][2].get<double>(), -std::numeric_limits<double>::infinity());
  // Errors name the file and the line, counting the line break inside the quotes.
  std::ofstream(path, std::ios::binary) << "a,b\n\"x\ny\",1\n2\n";
  try {
    ReadDesignCsv(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: expected 2 cells"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::binary) << "a,b\n1,2\n3,\"open\n";
  try {
    ReadDesignCsv(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: a quoted cell is not closed"), std::string::npos) << e.what();
  }
  try {
    ReadDesignCsv(path + ".missing");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".missing: cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace famvr
