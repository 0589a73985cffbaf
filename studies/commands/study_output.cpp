#include "studies/commands/study_output.h"

#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"

namespace famvr::commands {

nlohmann::json ActuatorInputJson(const std::string& path, const ActuatorData& data) {
  nlohmann::json j = ActuatorToJson(data);
  j["file"] = path;
  return j;
}

std::string CsvNumber(double x) { return FormatNumber(x); }

std::string CsvText(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string WriteOutput(const std::string& dir, const std::string& name, const std::string& contents) {
  EnsureDirectory(dir);
  const std::string path = dir + "/" + name;
  WriteFileAtomically(path, contents);
  return path;
}

}  // namespace famvr::commands
