#include "studies/io/json_fields.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace famvr {

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  try {
    return nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": invalid JSON: " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {  // e.g. a number beyond double's range (1e999)
    throw InputError(path + ": invalid JSON (a number is not finite as a double): " + e.what());
  }
}

std::string JsonValueText(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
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
