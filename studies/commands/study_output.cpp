#include "studies/commands/study_output.h"

#include "base/csv.h"
#include "studies/io/atomic_file.h"
#include "studies/io/number_format.h"

namespace famvr::commands {

nlohmann::json ActuatorInputJson(const std::string& path, const ActuatorData& data) {
  nlohmann::json j = ActuatorToJson(data);
  j["file"] = path;
  return j;
}

std::string CsvNumber(double x) { return FormatNumber(x); }

std::string CsvText(std::string_view text) { return CsvCell(text); }

std::string WriteOutput(const std::string& dir, const std::string& name, const std::string& contents) {
  EnsureDirectory(dir);
  const std::string path = dir + "/" + name;
  WriteFileAtomically(path, contents);
  return path;
}

}  // namespace famvr::commands
