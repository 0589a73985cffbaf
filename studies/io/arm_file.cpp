#include "studies/io/arm_file.h"

#include "core/recruitment.h"

namespace famvr {

ArmData ParseArmJson(const nlohmann::json& j, const std::string& file) {
  const FieldReader top(j, file);
  top.RejectUnknownKeys({"name", "source", "description", "r_pulley_m", "m_pulley_kg", "m_arm_kg", "L_arm_m",
                         "M_ext_kg", "b_damping_N_s_per_m", "g_m_per_s2", "P_sys_Pa", "units_per_bundle", "gains"});
  ArmData data;
  data.name = top.String("name");
  data.source = top.String("source");
  if (top.Has("description")) data.description = top.String("description");
  ArmParameters& a = data.arm;
  a.r_pulley_m = top.PositiveNumber("r_pulley_m");
  a.m_pulley_kg = top.NonNegativeNumber("m_pulley_kg");
  a.m_arm_kg = top.NonNegativeNumber("m_arm_kg");
  a.L_arm_m = top.PositiveNumber("L_arm_m");
  a.M_ext_kg = top.NonNegativeNumber("M_ext_kg");
  a.b_damping_N_s_per_m = top.NonNegativeNumber("b_damping_N_s_per_m");
  a.g_m_per_s2 = top.NonNegativeNumber("g_m_per_s2");
  a.P_sys_Pa = top.PositiveNumber("P_sys_Pa");
  a.units_per_bundle = top.Integer("units_per_bundle", 1, kMaxUnitsPerBundle);
  if (!(a.inertia_kg_m2() > 0.0)) top.Fail("m_arm_kg", "the arm needs a positive moment of inertia (all masses are 0)");

  const FieldReader gains = top.Object("gains");
  gains.RejectUnknownKeys({"KP_N_per_rad", "KI_N_per_rad_s", "KD_N_s_per_rad"});
  data.gains.KP_N_per_rad = gains.NonNegativeNumber("KP_N_per_rad");
  data.gains.KI_N_per_rad_s = gains.NonNegativeNumber("KI_N_per_rad_s");
  data.gains.KD_N_s_per_rad = gains.NonNegativeNumber("KD_N_s_per_rad");
  return data;
}

ArmData LoadArmFile(const std::string& path) { return ParseArmJson(ReadJsonFile(path), path); }

nlohmann::json ArmToJson(const ArmData& data) {
  const ArmParameters& a = data.arm;
  nlohmann::json j = {{"name", data.name},
                      {"source", data.source},
                      {"r_pulley_m", a.r_pulley_m},
                      {"m_pulley_kg", a.m_pulley_kg},
                      {"m_arm_kg", a.m_arm_kg},
                      {"L_arm_m", a.L_arm_m},
                      {"M_ext_kg", a.M_ext_kg},
                      {"b_damping_N_s_per_m", a.b_damping_N_s_per_m},
                      {"g_m_per_s2", a.g_m_per_s2},
                      {"P_sys_Pa", a.P_sys_Pa},
                      {"units_per_bundle", a.units_per_bundle},
                      {"gains",
                       {{"KP_N_per_rad", data.gains.KP_N_per_rad},
                        {"KI_N_per_rad_s", data.gains.KI_N_per_rad_s},
                        {"KD_N_s_per_rad", data.gains.KD_N_s_per_rad}}}};
  if (!data.description.empty()) j["description"] = data.description;
  return j;
}

}  // namespace famvr
