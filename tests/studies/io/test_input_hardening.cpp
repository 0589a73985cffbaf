// The input layer of issue 13: one JSON reader (depth limit, duplicate keys,
// overflow, BOM, escaped bytes), one numeric-field layer (plain decimal text,
// physical ranges), input paths that are folders, and the cleanup of temporary
// files when a signal ends the process.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/input_error.h"
#include "studies/io/atomic_file.h"
#include "studies/io/input_file.h"
#include "studies/io/json_fields.h"
#include "studies/io/numeric_field.h"
#include "tests/support/cli_runner.h"

namespace famvr {
namespace {

/// The InputError message of `f` ("" when it does not throw one).
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, DeepNestingIsAnInputErrorWithoutRecursion) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string message = InputErrorOf([&] { ParseJsonText(deep, "deep.json"); });
  EXPECT_NE(message.find("deep.json"), std::string::npos) << message;
  EXPECT_NE(message.find("nested deeper than 64"), std::string::npos) << message;
  // Exactly at the limit still parses; brackets inside strings and comments do not count.
  const std::string at_limit = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(ParseJsonText(at_limit, "ok.json"));
  EXPECT_NO_THROW(ParseJsonText("{\"a\": \"" + std::string(200, '[') + "\"} // " + std::string(200, '{'), "s.json"));
}

TEST(JsonReader, DuplicateKeyIsRejectedNamingItsPath) {
  const std::string message =
      InputErrorOf([] { ParseJsonText(R"({"trajectory": {"duration_s": 1, "duration_s": 2}})", "dup.json"); });
  EXPECT_NE(message.find("dup.json"), std::string::npos) << message;
  EXPECT_NE(message.find("trajectory.duration_s"), std::string::npos) << message;
  EXPECT_NE(message.find("twice"), std::string::npos) << message;
  // The same key in two different objects is fine, also inside arrays.
  const auto j = ParseJsonText(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 3}, {"x": 4}]})", "ok.json");
  EXPECT_EQ(j["c"][1]["x"], 4);
  const std::string in_array = InputErrorOf([] { ParseJsonText(R"({"c": [{"x": 3}, {"x": 4, "x": 5}]})", "a.json"); });
  EXPECT_NE(in_array.find("c[1].x"), std::string::npos) << in_array;
}

TEST(JsonReader, NumberOverflowingADoubleNamesFileAndField) {
  const std::string message = InputErrorOf([] { ParseJsonText(R"({"controller": {"KP": 1e999}})", "big.json"); });
  EXPECT_NE(message.find("big.json"), std::string::npos) << message;
  EXPECT_NE(message.find("controller.KP"), std::string::npos) << message;
  EXPECT_NE(message.find("outside the range of a double"), std::string::npos) << message;
  // A subnormal number is a number.
  EXPECT_DOUBLE_EQ(ParseJsonText(R"({"x": 1e-320})", "small.json")["x"].get<double>(), 1e-320);
}

TEST(JsonReader, BomAndCommentsAreAcceptedGarbageIsEscaped) {
  const auto j = ParseJsonText("\xEF\xBB\xBF// a comment\n{\"a\": 1 /* inline */}", "bom.json");
  EXPECT_EQ(j["a"], 1);
  const std::string message = InputErrorOf([] { ParseJsonText("{\"a\": \"\x80\xfe\xff\"}", "bin.json"); });
  ASSERT_NE(message.find("bin.json"), std::string::npos) << message;
  for (char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    EXPECT_TRUE(byte >= 0x20 && byte < 0x7f) << "raw byte " << static_cast<int>(byte) << " in: " << message;
  }
  EXPECT_NE(message.find("\\x"), std::string::npos) << message;
}

TEST(InputFile, FolderOrMissingFileIsAnInputErrorNamingThePath) {
  const std::string dir = famvr::testing::UniqueTempPath("harden_io_", "dir");
  std::filesystem::create_directories(dir);
  const std::string folder = InputErrorOf([&] { ReadJsonFile(dir); });
  EXPECT_NE(folder.find(dir), std::string::npos) << folder;
  EXPECT_NE(folder.find("is a folder"), std::string::npos) << folder;
  const std::string missing = InputErrorOf([&] { ReadJsonFile(dir + "/none.json"); });
  EXPECT_NE(missing.find("no such file"), std::string::npos) << missing;
  // Writing a file where a folder is fails naming it, too.
  const std::string write = InputErrorOf([&] { WriteFileAtomically(dir, "x"); });
  EXPECT_NE(write.find("is a folder"), std::string::npos) << write;
  std::filesystem::remove_all(dir);
}

TEST(NumericField, PlainDecimalTextOnly) {
  EXPECT_DOUBLE_EQ(ParseDecimalNumber("16", "--x"), 16.0);
  EXPECT_DOUBLE_EQ(ParseDecimalNumber("+2.5e-3", "--x"), 2.5e-3);
  EXPECT_DOUBLE_EQ(ParseDecimalNumber("1e-320", "--x"), 1e-320);  // subnormal, still a number
  for (const char* bad : {"0x10", " 5", "5 ", "1,5", "inf", "-inf", "nan", "", "1e999", "abc"}) {
    const std::string message = InputErrorOf([&] { ParseDecimalNumber(bad, "--pressure-kPa"); });
    EXPECT_NE(message.find("--pressure-kPa"), std::string::npos) << "accepted \"" << bad << "\"";
  }
  EXPECT_EQ(ParseDecimalInteger("7", "--n", 1, 10), 7);
  for (const char* bad : {"0x10", "010", "1e3", "7.0", "-1", "99999999999999999999999"}) {
    EXPECT_FALSE(InputErrorOf([&] { ParseDecimalInteger(bad, "--n", 0, 1000); }).empty()) << bad;
  }
}

TEST(NumericField, RangesNameTheFieldAndTheValue) {
  const std::string message = InputErrorOf([] { RequireInRange(1e308, ranges::kMassKg, "M_ext_kg"); });
  EXPECT_NE(message.find("M_ext_kg"), std::string::npos) << message;
  EXPECT_NE(message.find("1e+308"), std::string::npos) << message;
  EXPECT_NO_THROW(RequireInRange(0.25, ranges::kMassKg, "M_ext_kg"));
  EXPECT_FALSE(ranges::kModelScale.Contains(0.0));  // open at 0
  EXPECT_TRUE(ranges::kModelScale.Contains(10.0));
  // Through a field reader: the file, the dotted field and the value.
  const nlohmann::json j = {{"arm", {{"M_ext_kg", 1e308}}}};
  const FieldReader arm(j["arm"], "study.json", "arm");
  const std::string field = InputErrorOf([&] { arm.NumberIn("M_ext_kg", ranges::kMassKg); });
  EXPECT_NE(field.find("study.json: field \"arm.M_ext_kg\""), std::string::npos) << field;
}

TEST(AtomicFile, SignalRemovesTheTemporaryAndEndsTheProcessBySignal) {
  const std::string temporary = famvr::testing::UniqueTempPath("harden_sig_", "out.csv.tmp");
  for (int signal_number : {SIGINT, SIGTERM}) {
    std::ofstream(temporary) << "partial";
    ASSERT_TRUE(std::filesystem::exists(temporary));
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      InstallTemporaryFileCleanup();
      const PendingTemporaryFile pending(temporary);
      ::raise(signal_number);
      ::_exit(0);  // not reached: the handler re-raises with the default action
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exited normally";
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_FALSE(std::filesystem::exists(temporary)) << "the temporary survived signal " << signal_number;
  }
  std::filesystem::remove(temporary);
}

TEST(AtomicFile, UnregisteredFilesSurviveTheSignal) {
  const std::string kept = famvr::testing::UniqueTempPath("harden_sig_", "kept.csv");
  std::ofstream(kept) << "done";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    InstallTemporaryFileCleanup();
    { const PendingTemporaryFile pending(kept); }  // registered, then finished (renamed)
    ::raise(SIGINT);
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(std::filesystem::exists(kept));
  std::filesystem::remove(kept);
}

}  // namespace
}  // namespace famvr
