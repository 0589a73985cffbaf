#include "studies/io/arm_file.h"

#include "core/recruitment.h"

namespace famvr {

ArmData ParseArmJson(const nlohmann::json& j, const std::string& file) {
  const FieldReader top(j, file);
  top.RejectUnknownKeys({"name", "source", "description", "r_pulley_m", "m_pulley_kg", "m_arm_kg", "L_arm_m",
                         "M_ext_kg", "b_damping_N_s_per_m", "tau_c_N_m", "g_m_per_s2", "P_sys_Pa", "units_per_bundle",
                         "gains"});
  ArmData data;
  data.name = top.String("name");
  data.source = top.String("source");
  if (top.Has("description")) data.description = top.String("description");
  ArmParameters& a = data.arm;
  a.r_pulley_m = top.NumberIn("r_pulley_m", ranges::kLengthM);
  a.m_pulley_kg = top.NumberIn("m_pulley_kg", ranges::kMassKg);
  a.m_arm_kg = top.NumberIn("m_arm_kg", ranges::kMassKg);
  a.L_arm_m = top.NumberIn("L_arm_m", ranges::kLengthM);
  a.M_ext_kg = top.NumberIn("M_ext_kg", ranges::kMassKg);
  a.b_damping_N_s_per_m = top.NumberIn("b_damping_N_s_per_m", ranges::kDampingNsPerM);
  // X30: optional, 0 (the study) when absent.
  if (top.Has("tau_c_N_m")) a.tau_c_N_m = top.NumberIn("tau_c_N_m", ranges::kTorqueNm);
  a.g_m_per_s2 = top.NumberIn("g_m_per_s2", ranges::kGravity);
  a.P_sys_Pa = top.NumberIn("P_sys_Pa", ranges::kPressurePa);
  a.units_per_bundle = top.Integer("units_per_bundle", 1, kMaxUnitsPerBundle);
  if (!(a.inertia_kg_m2() > 0.0)) top.Fail("m_arm_kg", "the arm needs a positive moment of inertia (all masses are 0)");

  const FieldReader gains = top.Object("gains");
  gains.RejectUnknownKeys({"KP_N_per_rad", "KI_N_per_rad_s", "KD_N_s_per_rad"});
  data.gains.KP_N_per_rad = gains.NumberIn("KP_N_per_rad", ranges::kGain);
  data.gains.KI_N_per_rad_s = gains.NumberIn("KI_N_per_rad_s", ranges::kGain);
  data.gains.KD_N_s_per_rad = gains.NumberIn("KD_N_s_per_rad", ranges::kGain);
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
  if (a.tau_c_N_m != 0.0) j["tau_c_N_m"] = a.tau_c_N_m;  // X30; absent: the study's 0
  if (!data.description.empty()) j["description"] = data.description;
  return j;
}

}  // namespace famvr
