#pragma once
// Plant files (data/arm.json): Table 3 of the study, P_sys, N and PID gains.

#include <nlohmann/json.hpp>
#include <string>

#include "core/arm_plant.h"
#include "core/pid_controller.h"
#include "studies/io/json_fields.h"

namespace famvr {

struct ArmData {
  std::string name;
  std::string source;
  std::string description;  ///< optional: what the file is (kept on output when set)
  ArmParameters arm;
  PidGains gains;
};

ArmData ParseArmJson(const nlohmann::json& j, const std::string& file);
ArmData LoadArmFile(const std::string& path);
nlohmann::json ArmToJson(const ArmData& data);

}  // namespace famvr
