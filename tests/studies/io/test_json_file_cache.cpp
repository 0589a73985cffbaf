// ReadJsonFile parses a file read again unchanged only once per process (json_fields.cpp); a
// changed file (size or modification time) is read anew, and a missing one is still an error.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "base/input_error.h"
#include "studies/io/json_fields.h"
#include "tests/support/temp_path.h"

namespace famvr {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(ReadJsonFile, AChangedFileIsReadAgainEvenAtTheSameSize) {
  const std::string path = testing::UniqueTempPath("cache_", "a.json");
  WriteText(path, R"({"x": 1})");
  EXPECT_EQ(ReadJsonFile(path)["x"], 1);
  EXPECT_EQ(ReadJsonFile(path)["x"], 1);  // from the cache
  WriteText(path, R"({"x": 2})");         // the same size: the modification time tells
  std::filesystem::last_write_time(path, std::filesystem::last_write_time(path) + std::chrono::seconds(1));
  EXPECT_EQ(ReadJsonFile(path)["x"], 2);
  WriteText(path, R"({"x": 30})");  // another size
  EXPECT_EQ(ReadJsonFile(path)["x"], 30);
  std::filesystem::remove(path);
  EXPECT_THROW(ReadJsonFile(path), InputError);
}

TEST(ReadJsonFile, ABadFileIsRefusedEveryTime) {
  const std::string path = testing::UniqueTempPath("cache_", "bad.json");
  WriteText(path, R"({"x": )");
  EXPECT_THROW(ReadJsonFile(path), InputError);
  EXPECT_THROW(ReadJsonFile(path), InputError);
}

}  // namespace
}  // namespace famvr
