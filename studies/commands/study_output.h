#pragma once
// Shared pieces of the study commands' outputs: the inputs record every output
// carries, CSV text with FormatNumber, and atomic writes of DIR/<name>.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "studies/io/actuator_file.h"

namespace famvr::commands {

/// {"file": path, ...the actuator's fields (ActuatorToJson)}: the actuator that produced an output.
nlohmann::json ActuatorInputJson(const std::string& path, const ActuatorData& data);

/// One CSV field: numbers via FormatNumber, text quoted when it holds a comma, quote or newline.
std::string CsvNumber(double x);
std::string CsvText(std::string_view text);

/// Writes `contents` to dir/name atomically; returns the path.
std::string WriteOutput(const std::string& dir, const std::string& name, const std::string& contents);
inline std::string WriteJsonOutput(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  return WriteOutput(dir, name, j.dump(2) + "\n");
}

}  // namespace famvr::commands
