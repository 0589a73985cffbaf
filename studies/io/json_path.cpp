#include "studies/io/json_path.h"

#include <string>

#include "base/input_error.h"
#include "studies/io/json_fields.h"

namespace famvr {

namespace {
/// A segment that indexes an array ("bundle.units.1.count"): decimal digits only.
bool IsIndex(const std::string& segment) {
  if (segment.empty() || segment.size() > 9) return false;
  for (char c : segment) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}
}  // namespace

std::vector<std::string> SplitJsonPath(std::string_view path) {
  if (path.empty()) throw InputError("empty field path");
  std::vector<std::string> segments;
  size_t begin = 0;
  while (true) {
    const size_t dot = path.find('.', begin);
    const std::string_view segment = path.substr(begin, dot == std::string_view::npos ? path.npos : dot - begin);
    if (segment.empty()) {
      throw InputError("field path \"" + std::string(path) + "\" has an empty segment (write fields as a.b.c)");
    }
    segments.emplace_back(segment);
    if (dot == std::string_view::npos) break;
    begin = dot + 1;
  }
  return segments;
}

const nlohmann::json* FindJsonPath(const nlohmann::json& root, std::string_view path) {
  const nlohmann::json* node = &root;
  for (const std::string& segment : SplitJsonPath(path)) {
    if (node->is_array() && IsIndex(segment)) {
      const size_t index = std::stoul(segment);
      if (index >= node->size()) return nullptr;
      node = &(*node)[index];
      continue;
    }
    if (!node->is_object()) return nullptr;
    const auto it = node->find(segment);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

const nlohmann::json& GetJsonPath(const nlohmann::json& root, std::string_view path) {
  const nlohmann::json* node = &root;
  std::string walked;
  for (const std::string& segment : SplitJsonPath(path)) {
    if (node->is_array() && IsIndex(segment)) {
      const size_t index = std::stoul(segment);
      walked += "." + segment;
      if (index >= node->size()) {
        throw InputError("field \"" + std::string(path) + "\": \"" + walked + "\" is missing (the array has " +
                         std::to_string(node->size()) + " entries)");
      }
      node = &(*node)[index];
      continue;
    }
    if (!node->is_object()) {
      throw InputError("field \"" + std::string(path) + "\": \"" + walked + "\" is not an object (it is " +
                       JsonValueText(*node) + ")");
    }
    walked += (walked.empty() ? "" : ".") + segment;
    const auto it = node->find(segment);
    if (it == node->end()) throw InputError("field \"" + std::string(path) + "\": \"" + walked + "\" is missing");
    node = &*it;
  }
  return *node;
}

void SetJsonPath(nlohmann::json& root, std::string_view path, nlohmann::json value) {
  const std::vector<std::string> segments = SplitJsonPath(path);
  nlohmann::json* node = &root;
  std::string walked;
  for (size_t i = 0; i < segments.size(); ++i) {
    if (node->is_array() && IsIndex(segments[i])) {  // an existing entry of an array (a listed MU)
      const size_t index = std::stoul(segments[i]);
      walked += (walked.empty() ? "" : ".") + segments[i];
      if (index >= node->size()) {
        throw InputError("field \"" + std::string(path) + "\": cannot set it, \"" + walked +
                         "\" is missing (the array has " + std::to_string(node->size()) + " entries)");
      }
      nlohmann::json& entry = (*node)[index];
      if (i + 1 == segments.size()) {
        entry = std::move(value);
        return;
      }
      node = &entry;
      continue;
    }
    if (node->is_null()) *node = nlohmann::json::object();
    if (!node->is_object()) {
      throw InputError("field \"" + std::string(path) + "\": cannot set it, \"" +
                       (walked.empty() ? std::string("the study") : walked) + "\" is not an object (it is " +
                       JsonValueText(*node) + ")");
    }
    walked += (walked.empty() ? "" : ".") + segments[i];
    nlohmann::json& child = (*node)[segments[i]];
    if (i + 1 == segments.size()) {
      child = std::move(value);
      return;
    }
    node = &child;
  }
}

}  // namespace famvr
