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

/// One CSV field holding a number: FormatNumber's text (shortest round trip; never quoted).
std::string CsvNumber(double x);
/// One CSV field holding text: base/csv.h's CsvCell (quoted when it holds a comma, a quote or a
/// line break, has a blank at either end or begins with '#').
std::string CsvText(std::string_view text);

/// Writes `contents` to dir/name atomically; returns the path.
std::string WriteOutput(const std::string& dir, const std::string& name, const std::string& contents);
inline std::string WriteJsonOutput(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  return WriteOutput(dir, name, j.dump(2) + "\n");
}

}  // namespace famvr::commands
