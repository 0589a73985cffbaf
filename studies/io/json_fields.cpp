#include "studies/io/json_fields.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "base/input_files.h"
#include "studies/io/input_file.h"

namespace famvr {

namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

/// Checks the nesting depth before nlohmann sees the text (strings and comments
/// skipped), so a file nested 100,000 levels deep is refused without recursion.
void CheckJsonDepth(std::string_view text, const std::string& file) {
  int depth = 0;
  long line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\')
          ++i;
        else if (text[i] == '\n')
          ++line;
      }
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      --i;
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      for (i += 2; i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/'); ++i) line += text[i] == '\n';
      ++i;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) {
        throw InputError(file + ": line " + std::to_string(line) + ": JSON nested deeper than " +
                         std::to_string(kMaxJsonDepth) + " levels");
      }
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

/// Tracks the field being parsed (for messages) and rejects duplicate keys.
class KeyTracker {
 public:
  explicit KeyTracker(const std::string& file) : file_(file) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_.push_back({event == Event::array_start, 0, {}, ElementPath(), {}});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case Event::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        field_ = top.path.empty() ? top.key : top.path + "." + top.key;
        if (!top.keys.insert(top.key).second) {
          throw InputError(file_ + ": field \"" + PrintableText(field_) +
                           "\": given twice in the same object (a duplicate key; remove one)");
        }
        break;
      }
      case Event::value:
        ElementPath();
        break;
    }
    return true;
  }
  /// The last field whose key was read ("" before the first key).
  const std::string& field() const { return field_; }

 private:
  struct Frame {
    bool is_array = false;
    size_t index = 0;
    std::set<std::string> keys;
    std::string path;
    std::string key;
  };
  /// The path of the element starting now (advances the index of an enclosing array).
  std::string ElementPath() {
    if (frames_.empty()) return "";
    Frame& top = frames_.back();
    if (top.is_array) return top.path + "[" + std::to_string(top.index++) + "]";
    return top.path.empty() ? top.key : top.path + "." + top.key;
  }

  const std::string& file_;
  std::vector<Frame> frames_;
  std::string field_;
};

}  // namespace

nlohmann::json ParseJsonText(std::string_view text, const std::string& file) {
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  CheckJsonDepth(text, file);
  KeyTracker tracker(file);
  try {
    return nlohmann::json::parse(text.begin(), text.end(), std::ref(tracker), /*allow_exceptions=*/true,
                                 /*ignore_comments=*/true);
  } catch (const nlohmann::json::out_of_range& e) {
    // nlohmann reports a number outside the range of a double as out_of_range 406.
    throw InputError(
        file + ": " +
        (tracker.field().empty() ? std::string() : "near field \"" + PrintableText(tracker.field()) + "\": ") +
        "a number is outside the range of a double: " + PrintableText(e.what(), 200));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": invalid JSON: " + PrintableText(e.what(), 200));
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  // A file read again unchanged (the same size and modification time) is parsed once per process:
  // a Python loop over famvr.simulate reads the study's actuator and arm files on every call, and
  // parsing them was an eighth of a short lift's call. Small files only, at most 256 of them.
  // The cache is keyed by the file opened (a rerun's recorded copy) and remembers the bytes, so a
  // cached read is noted in the run's log of files read like any other (base/input_files.h).
  struct Entry {
    std::uintmax_t size;
    std::filesystem::file_time_type mtime;
    std::string bytes;
    nlohmann::json value;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  const std::string open = InputPathToOpen(path);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(open, ec);
  const std::filesystem::file_time_type mtime =
      ec ? std::filesystem::file_time_type() : std::filesystem::last_write_time(open, ec);
  const bool cacheable = !ec && size <= (std::uintmax_t{1} << 20);
  if (cacheable) {
    const std::lock_guard lock(mutex);
    const auto it = cache.find(open);
    if (it != cache.end() && it->second.size == size && it->second.mtime == mtime) {
      NoteInputRead(path, it->second.bytes);
      return it->second.value;
    }
  }
  std::string bytes = ReadInputFile(path);
  nlohmann::json value = ParseJsonText(bytes, path);
  if (cacheable) {
    const std::lock_guard lock(mutex);
    if (cache.size() >= 256) cache.clear();
    cache[open] = Entry{size, mtime, std::move(bytes), value};
  }
  return value;
}

std::string JsonValueText(const nlohmann::json& value) {
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return PrintableText(text, 80);
}

FieldReader::FieldReader(const nlohmann::json& object, std::string file, std::string prefix)
    : object_(object), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!object_.is_object()) {
    throw InputError(file_ + ": " + (prefix_.empty() ? std::string("top level") : "field \"" + prefix_ + "\"") +
                     ": expected a JSON object, got " + JsonValueText(object_));
  }
}

std::string FieldReader::FieldPath(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void FieldReader::Fail(std::string_view key, const std::string& message) const {
  throw InputError(file_ + ": field \"" + FieldPath(key) + "\": " + message);
}

bool FieldReader::Has(std::string_view key) const { return object_.contains(key); }

const nlohmann::json& FieldReader::Get(std::string_view key) const {
  const auto it = object_.find(key);
  if (it == object_.end()) Fail(key, "missing");
  return *it;
}

double FieldReader::Number(std::string_view key) const {
  const nlohmann::json& value = Get(key);
  if (!value.is_number()) Fail(key, "expected a number, got " + JsonValueText(value));
  const double x = value.get<double>();
  if (!std::isfinite(x)) Fail(key, "expected a finite number, got " + JsonValueText(value));
  return x;
}

double FieldReader::PositiveNumber(std::string_view key) const {
  const double x = Number(key);
  if (!(x > 0.0)) Fail(key, "must be > 0, got " + JsonValueText(Get(key)));
  return x;
}

double FieldReader::NonNegativeNumber(std::string_view key) const {
  const double x = Number(key);
  if (!(x >= 0.0)) Fail(key, "must be >= 0, got " + JsonValueText(Get(key)));
  return x;
}

double FieldReader::NumberInRange(std::string_view key, double lo, double hi) const {
  const double x = Number(key);
  if (!(x > lo && x < hi)) {
    std::ostringstream message;
    message << "must be between " << lo << " and " << hi << " (exclusive), got " << JsonValueText(Get(key));
    Fail(key, message.str());
  }
  return x;
}

double FieldReader::NumberIn(std::string_view key, const NumericRange& range) const {
  const double x = Number(key);
  if (!range.Contains(x)) Fail(key, "must be " + range.Text() + ", got " + JsonValueText(Get(key)));
  return x;
}

int FieldReader::Integer(std::string_view key, int lo, int hi) const {
  const nlohmann::json& value = Get(key);
  if (!value.is_number_integer()) Fail(key, "expected an integer, got " + JsonValueText(value));
  const auto x = value.get<long long>();
  if (x < lo || x > hi) {
    Fail(key, "must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                  JsonValueText(value));
  }
  return static_cast<int>(x);
}

bool FieldReader::Boolean(std::string_view key) const {
  const nlohmann::json& value = Get(key);
  if (!value.is_boolean()) Fail(key, "expected true or false, got " + JsonValueText(value));
  return value.get<bool>();
}

std::string FieldReader::String(std::string_view key) const {
  const nlohmann::json& value = Get(key);
  if (!value.is_string()) Fail(key, "expected a string, got " + JsonValueText(value));
  return value.get<std::string>();
}

std::vector<double> FieldReader::NumberArray(std::string_view key) const {
  const nlohmann::json& value = Get(key);
  if (!value.is_array()) Fail(key, "expected an array of numbers, got " + JsonValueText(value));
  std::vector<double> numbers;
  for (size_t i = 0; i < value.size(); ++i) {
    const nlohmann::json& item = value[i];
    if (!item.is_number() || !std::isfinite(item.get<double>())) {
      Fail(std::string(key) + "[" + std::to_string(i) + "]", "expected a finite number, got " + JsonValueText(item));
    }
    numbers.push_back(item.get<double>());
  }
  return numbers;
}

FieldReader FieldReader::Object(std::string_view key) const { return FieldReader(Get(key), file_, FieldPath(key)); }

void FieldReader::RejectUnknownKeys(std::initializer_list<std::string_view> allowed) const {
  for (const auto& item : object_.items()) {
    bool known = false;
    for (std::string_view name : allowed) known = known || name == item.key();
    if (!known) {
      std::string list;
      for (std::string_view name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
      Fail(item.key(), "unknown field (known: " + list + ")");
    }
  }
}

}  // namespace famvr
