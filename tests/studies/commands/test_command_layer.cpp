// The command layer (studies/commands/): one option table per command, the arguments of both
// front ends validated by it, and the docs page generated from it.

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "studies/commands/command_registry.h"
#include "studies/commands/option_table.h"

namespace famvr::commands {
namespace {

struct Toy {
  int count = 3;
  double scale = 1.5;
  std::uint64_t seed = 7;
  bool quick = false;
  std::string mode = "fast";
  std::string out;
  std::optional<double> limit;
  std::vector<double> grid = {1.0, 2.0};
  std::vector<int> points = {4};
};

const Command<Toy>& ToyCommand() {
  static const Command<Toy> command{
      {.name = "toy-cmd", .python = "toy_cmd", .description = "a table to test the table"},
      {{{.flag = "--count", .python = "count", .help = "h", .range = NumericRange{2, 10}}, &Toy::count},
       {{.flag = "--scale", .python = "scale", .help = "h", .unit = "-", .range = NumericRange{0.0, 1.0, true, false}},
        &Toy::scale},
       {{.flag = "--seed", .python = "seed", .help = "h"}, &Toy::seed},
       {{.flag = "--quick", .python = "quick", .help = "h", .excludes = {"--limit"}}, &Toy::quick},
       {{.flag = "--mode", .python = "mode", .help = "h", .choices = {"fast", "slow"}}, &Toy::mode},
       {{.flag = "--out", .python = "out", .help = "h", .required = true, .path = true}, &Toy::out},
       {{.flag = "--limit", .python = "limit", .help = "h", .unit = "N", .range = NumericRange{0.0, 5.0}}, &Toy::limit},
       {{.flag = "--grid", .python = "grid", .help = "h", .range = NumericRange{0.0, 10.0, false, true}}, &Toy::grid},
       {{.flag = "--points", .python = "points", .help = "h"}, &Toy::points}}};
  return command;
}

Toy Cli(const nlohmann::json& args) { return FromArguments(ToyCommand(), args, false); }
Toy Py(const nlohmann::json& args) { return FromArguments(ToyCommand(), args, true); }

std::string CliError(const nlohmann::json& args) {
  try {
    Cli(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
std::string PyError(const nlohmann::json& args) {
  try {
    Py(args);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(OptionTable, ValuesReachTheirMembersAndMissingOnesKeepTheDefaults) {
  const Toy t = Cli({{"out", "d"},
                     {"count", 5},
                     {"scale", 0.25},
                     {"seed", 18446744073709551615ull},
                     {"quick", true},
                     {"mode", "slow"},
                     {"grid", {0.0, 9.5}},
                     {"points", 6}});
  EXPECT_EQ(t.count, 5);
  EXPECT_EQ(t.scale, 0.25);
  EXPECT_EQ(t.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(t.quick);
  EXPECT_EQ(t.mode, "slow");
  EXPECT_EQ(t.out, "d");
  EXPECT_FALSE(t.limit.has_value());
  EXPECT_EQ(t.grid, (std::vector<double>{0.0, 9.5}));
  EXPECT_EQ(t.points, (std::vector<int>{6}));  // a scalar is a list of one
  const Toy d = Cli({{"out", "d"}, {"count", nullptr}});
  EXPECT_EQ(d.count, 3);
  EXPECT_EQ(d.scale, 1.5);
  EXPECT_EQ(d.grid, (std::vector<double>{1.0, 2.0}));
}

TEST(OptionTable, RangesHoldAtBothEndsOpenOrClosed) {
  EXPECT_EQ(Cli({{"out", "d"}, {"count", 2}}).count, 2);
  EXPECT_EQ(Cli({{"out", "d"}, {"count", 10}}).count, 10);
  EXPECT_EQ(CliError({{"out", "d"}, {"count", 1}}), "--count: must be >= 2 and <= 10, got 1");
  EXPECT_EQ(CliError({{"out", "d"}, {"count", 11}}), "--count: must be >= 2 and <= 10, got 11");
  EXPECT_EQ(CliError({{"out", "d"}, {"scale", 0.0}}), "--scale: must be > 0 and <= 1, got 0");
  EXPECT_EQ(Cli({{"out", "d"}, {"scale", 1.0}}).scale, 1.0);
  EXPECT_EQ(Cli({{"out", "d"}, {"scale", 5e-324}}).scale, 5e-324);
  EXPECT_EQ(CliError({{"out", "d"}, {"grid", {1.0, 10.0}}}), "--grid: must be >= 0 and < 10, got 10");
  EXPECT_EQ(Cli({{"out", "d"}, {"limit", 5.0}}).limit, 5.0);
  EXPECT_EQ(CliError({{"out", "d"}, {"limit", -1e-300}}), "--limit: must be >= 0 and <= 5, got -1e-300");
}

TEST(OptionTable, NonFiniteWrongTypesAndUnknownNamesAreRefusedByName) {
  EXPECT_EQ(CliError({{"out", "d"}, {"scale", std::nan("")}}), "--scale: must be finite, got nan");
  EXPECT_EQ(PyError({{"scale", std::numeric_limits<double>::infinity()}}), "toy_cmd: scale must be finite, got inf");
  EXPECT_THROW(Py({{"count", "5"}}), ArgumentTypeError);
  EXPECT_EQ(PyError({{"count", "5"}}), "toy_cmd: count must be an integer, got a text '5'");
  EXPECT_EQ(PyError({{"count", 2.5}}), "toy_cmd: count must be an integer, got a number 2.5");
  EXPECT_EQ(Py({{"count", 4.0}}).count, 4);  // an integral float is an integer
  EXPECT_EQ(PyError({{"count", true}}), "toy_cmd: count must be an integer, got a bool true");
  EXPECT_EQ(PyError({{"quick", 1}}), "toy_cmd: quick must be a bool, got an integer 1");
  EXPECT_EQ(PyError({{"seed", -1}}), "toy_cmd: seed must be between 0 and 18446744073709551615, got -1");
  EXPECT_EQ(PyError({{"count", 1e300}}), "toy_cmd: count must be between -2147483648 and 2147483647, got 1e+300");
  EXPECT_EQ(PyError({{"mode", "medium"}}), "toy_cmd: mode must be one of fast, slow, got 'medium'");
  EXPECT_THROW(Py({{"colour", 1}}), ArgumentTypeError);
  EXPECT_EQ(PyError({{"colour", 1}}), "toy_cmd: unexpected argument 'colour'");
  EXPECT_EQ(CliError({{"colour", 1}}), "toy-cmd: unexpected argument 'colour'");
}

TEST(OptionTable, RequiredOnTheCommandLineAndExclusionsBothWays) {
  EXPECT_EQ(CliError(nlohmann::json::object()), "--out is required");
  EXPECT_EQ(Py(nlohmann::json::object()).out, "");  // Python: in memory
  EXPECT_EQ(CliError({{"out", "d"}, {"quick", true}, {"limit", 1.0}}), "--quick excludes --limit");
  EXPECT_EQ(PyError({{"quick", true}, {"limit", 1.0}}), "toy_cmd: quick excludes limit");
  EXPECT_EQ(Cli({{"out", "d"}, {"quick", false}, {"limit", 1.0}}).limit, 1.0);  // false is "not given"
}

TEST(OptionTable, DefaultsAndDescriptionComeFromTheStruct) {
  const nlohmann::json d = Defaults(ToyCommand());
  EXPECT_EQ(d["count"], 3);
  EXPECT_EQ(d["scale"], 1.5);
  EXPECT_EQ(d["mode"], "fast");
  EXPECT_TRUE(d["out"].is_null());    // "" is "not given"
  EXPECT_TRUE(d["limit"].is_null());  // no default
  EXPECT_EQ(d["grid"], nlohmann::json({1.0, 2.0}));
  const nlohmann::json desc = Describe(ToyCommand());
  ASSERT_EQ(desc["options"].size(), ToyCommand().options.size());
  EXPECT_EQ(desc["options"][0]["kind"], "INT");
  EXPECT_EQ(desc["options"][1]["range"]["text"], "> 0 and <= 1");
  EXPECT_EQ(desc["options"][5]["kind"], "PATH");
  EXPECT_EQ(desc["options"][7]["kind"], "FLOAT,...");
}

// The registry: names unique, each Python keyword the flag in snake_case (up to case: c_SF for
// --c-sf), every default accepted back by its own table.
TEST(CommandRegistry, NamesAreUniqueAndKeywordsAreTheFlagsInSnakeCase) {
  std::set<std::string> names, pythons;
  ASSERT_GE(AllCommands().size(), 21u);
  for (const CommandEntry& e : AllCommands()) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_TRUE(pythons.insert(e.python).second) << e.python;
    EXPECT_EQ(FindCommand(e.name), &e);
    std::set<std::string> keywords;
    for (const nlohmann::json& o : e.options) {
      const std::string flag = o["flag"], python = o["python"];
      EXPECT_TRUE(keywords.insert(python).second) << e.name << " " << python;
      std::string snake;
      for (char c : flag.substr(flag.rfind("--", 0) == 0 ? 2 : 0)) {
        snake += c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      }
      std::string lower;
      for (char c : python) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (flag.rfind("--", 0) == 0) {
        EXPECT_EQ(lower, snake) << e.name << " " << flag;
      }
      EXPECT_TRUE(e.defaults.contains(python)) << e.name << " " << python;
    }
  }
}

TEST(CommandRegistry, ThreadsMeanTheSameInEveryCommand) {
  int with_threads = 0;
  for (const CommandEntry& e : AllCommands()) {
    for (const nlohmann::json& o : e.options) {
      if (o["flag"] != "--threads") continue;
      ++with_threads;
      EXPECT_EQ(o["range"]["lo"], 0.0) << e.name;  // 0 = OMP_NUM_THREADS or all cores, everywhere
      EXPECT_FALSE(o["range"]["lo_open"].get<bool>()) << e.name;
      EXPECT_EQ(e.defaults["threads"], 0) << e.name;
      EXPECT_NE(o["help"].get<std::string>().find("0: OMP_NUM_THREADS"), std::string::npos) << e.name;
    }
  }
  EXPECT_GE(with_threads, 9);
}

// docs/input_ranges.md's generated section equals the tables (regenerate: make docs).
TEST(CommandRegistry, TheCommittedOptionsPageIsTheGeneratedOne) {
  std::ifstream f(std::string(FAMVR_SOURCE_DIR) + "/docs/input_ranges.md");
  ASSERT_TRUE(f) << "docs/input_ranges.md";
  std::stringstream text;
  text << f.rdbuf();
  const std::string page = text.str();
  const std::string begin = "<!-- generated by famvr_option_docs: begin -->\n";
  const std::string end = "<!-- generated by famvr_option_docs: end -->";
  const auto a = page.find(begin), b = page.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(page.substr(a + begin.size(), b - a - begin.size()), CommandOptionsMarkdown())
      << "docs/input_ranges.md is stale: run `make docs`";
}

}  // namespace
}  // namespace famvr::commands
