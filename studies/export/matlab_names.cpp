#include "studies/export/matlab_names.h"

namespace famvr {

namespace {
bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
}  // namespace

std::string MatlabIdentifier(const std::string& name) {
  std::string id;
  for (char c : name) id += IsLetter(c) || IsDigit(c) || c == '_' ? c : '_';
  if (id.empty() || !IsLetter(id[0])) id = "x" + id;
  if (id.size() > kMatlabNameLengthMax) id.resize(kMatlabNameLengthMax);
  return id;
}

std::string MatlabNameSet::Add(const std::string& original) {
  const std::string base = MatlabIdentifier(original);
  std::string id = base;
  for (int k = 2; taken_.count(id) > 0; ++k) {
    std::string suffix(1, '_');  // (not "_" + ...: GCC 12's false -Wrestrict)
    suffix += std::to_string(k);
    id = base.substr(0, kMatlabNameLengthMax - suffix.size()) + suffix;
  }
  taken_.insert(id);
  return id;
}

}  // namespace famvr
