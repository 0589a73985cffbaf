#pragma once
// Validated reading of JSON objects: every error names the file, the field
// (as a dotted path) and the offending value.

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "base/input_error.h"
#include "studies/io/numeric_field.h"

namespace famvr {

/// JSON objects and arrays may nest at most this deep (a study nests about 5 levels).
inline constexpr int kMaxJsonDepth = 64;

/// Parses a JSON file (ReadInputFile, then ParseJsonText): the one JSON reader of famvr.
nlohmann::json ReadJsonFile(const std::string& path);

/// Parses JSON text read from `file` (named in messages). // and /* */ comments are
/// allowed and a UTF-8 byte order mark is skipped. Throws InputError naming the file
/// (line, field) for a syntax error, nesting deeper than kMaxJsonDepth, a key given
/// twice in one object, or a number outside the range of a double (e.g. 1e999).
/// Quoted bytes in messages are escaped (PrintableText).
nlohmann::json ParseJsonText(std::string_view text, const std::string& file);

/// Reads the fields of one JSON object, e.g. FieldReader(j, "data/arm.json").
class FieldReader {
 public:
  /// `file` names the source in messages; `prefix` is the object's dotted path ("" at the top).
  FieldReader(const nlohmann::json& object, std::string file, std::string prefix = "");

  bool Has(std::string_view key) const;
  const nlohmann::json& Get(std::string_view key) const;                   ///< throws if missing
  double Number(std::string_view key) const;                               ///< finite number
  double PositiveNumber(std::string_view key) const;                       ///< > 0
  double NonNegativeNumber(std::string_view key) const;                    ///< >= 0
  double NumberInRange(std::string_view key, double lo, double hi) const;  ///< lo < x < hi
  int Integer(std::string_view key, int lo, int hi) const;                 ///< lo <= x <= hi
  /// Finite and inside the field's physical range (numeric_field.h, docs/input_ranges.md).
  double NumberIn(std::string_view key, const NumericRange& range) const;
  bool Boolean(std::string_view key) const;
  std::string String(std::string_view key) const;
  std::vector<double> NumberArray(std::string_view key) const;  ///< finite numbers
  FieldReader Object(std::string_view key) const;

  /// Throws for any key not in `allowed`.
  void RejectUnknownKeys(std::initializer_list<std::string_view> allowed) const;

  /// "file: field "prefix.key": message".
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;
  std::string FieldPath(std::string_view key) const;
  const std::string& file() const { return file_; }
  const nlohmann::json& json() const { return object_; }

 private:
  const nlohmann::json& object_;
  std::string file_;
  std::string prefix_;
};

/// Compact text of a JSON value for messages (long values are cut).
std::string JsonValueText(const nlohmann::json& value);

}  // namespace famvr
