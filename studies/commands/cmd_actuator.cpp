// famvr actuator: evaluate the force model of docs/model.md section 2 at one point,
// or invert it for the pressure that gives a force (section 6).

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "core/pressure_inversion.h"
#include "core/recruitment.h"
#include "studies/commands/command_common.h"
#include "studies/commands/command_list.h"
#include "studies/commands/command_runs.h"
#include "studies/io/actuator_file.h"
#include "studies/io/json_number.h"

namespace famvr::commands {

nlohmann::json RunActuator(const ActuatorCommandOptions& o) {
  const ActuatorData data = LoadActuatorFile(o.actuator_file);
  const Actuator& actuator = data.actuator;
  const double p_sys = o.psys_kPa * 1e3;
  ValidateSupplyPressure(data, p_sys, "--psys-kPa");
  if (!o.strain) throw InputError("--strain is required");
  const double strain = *o.strain;
  ValidateStrainInsideBraid(actuator, strain, "--strain");

  if (o.invert_force_N) {
    if (o.pressure_kPa) throw InputError("--pressure-kPa and --invert-force-N exclude each other");
    const PressureSolution solution = SolvePressureForForce(actuator, *o.invert_force_N, strain, o.units, p_sys);
    return {{"force_N", *o.invert_force_N},
            {"strain", strain},
            {"units", o.units},
            {"psys_Pa", p_sys},
            {"pressure_Pa", solution.pressure_pa},
            {"reachable", solution.reachable},
            {"achieved_force_N", o.units * actuator.Force(solution.pressure_pa, strain)},
            {"iterations", solution.iterations}};
  }
  if (!o.pressure_kPa) throw InputError("give --pressure-kPa (evaluate) or --invert-force-N (invert)");
  const double p = *o.pressure_kPa * 1e3;
  if (p > data.pressure_max_pa) {
    std::cerr << "famvr: warning: --pressure-kPa " << *o.pressure_kPa << " is beyond the fits' valid range (up to "
              << data.pressure_max_pa / 1e3 << " kPa)\n";
  }
  const ActuatorGeometry& g = actuator.geometry();
  const bool buckled = actuator.Buckled(p, strain);
  nlohmann::json out = {
      {"actuator", data.name},
      {"pressure_Pa", p},
      {"strain", strain},
      {"force_ideal_N", IdealForce(g, p, strain)},
      {"force_N", actuator.Force(p, strain)},
      {"kappa_F", NumberOrNull<nlohmann::json>(actuator.KappaF(p))},
      {"kappa_eps", NumberOrNull<nlohmann::json>(actuator.KappaEps(p))},
      {"free_strain", actuator.FreeStrain(p)},
      {"buckled", buckled},
      {"threshold_pressure_Pa", NumberOrNull<nlohmann::json>(actuator.ThresholdPressure(strain, data.pressure_max_pa))},
      {"volume_m3", g.Volume(strain)},
      {"dV_dstrain_m3", g.VolumeStrainDerivative(strain)},
      {"psys_Pa", p_sys},
      {"max_force_N", actuator.MaxForce(p_sys, strain)},
      {"units", o.units},
      {"bundle_force_N", o.units * actuator.Force(p, strain)}};
  if (actuator.resistive()) {  // docs/model.md section 17: X25 is force_N; the compression and X29
    const double compression = actuator.Compression(p, strain);
    out["resistive"] = ResistiveToJson(actuator.resistive_parameters());
    out["compression"] = compression;
    out["bulge_mm"] = 1e3 * BulgeM(g.l0_m, compression);
  }
  return out;
}

const Command<ActuatorCommandOptions>& ActuatorCommand() {
  using O = ActuatorCommandOptions;
  static const Command<O> command{
      {.name = "actuator",
       .python = "actuator",
       .description =
           "Evaluate the FAM force model (docs/model.md E11-E15, E26; with a resistive block the net force X25\n"
           "and the bulge X29 of section 17) at a pressure and strain, or invert it for the pressure that gives a\n"
           "force. Prints one JSON object."},
      {
          ActuatorRow(&O::actuator_file),
          {{.flag = "--pressure-kPa",
            .python = "pressure_kPa",
            .help = "applied pressure",
            .unit = "kPa",
            .range = NumericRange{0.0, kPressureKPa.hi}},
           &O::pressure_kPa},
          {{.flag = "--strain",
            .python = "strain",
            .help = "strain eps = (l0 - l) / l0, > 0 is contraction",
            .unit = "-",
            .range = NumericRange{ActuatorGeometry::kMinStrain, ActuatorGeometry::kMaxStrain, true, true}},
           &O::strain},
          {{.flag = "--invert-force-N",
            .python = "invert_force_N",
            .help = "find the smallest pressure giving this bundle force (units MUs at one pressure)",
            .unit = "N",
            .range = ranges::kForceN},
           &O::invert_force_N},
          {{.flag = "--units",
            .python = "units",
            .help = "number of MUs acting together",
            .range = NumericRange{1, kMaxUnitsPerBundle}},
           &O::units},
          SupplyPressureRow(&O::psys_kPa),
      }};
  return command;
}

CommandEntry ActuatorEntry() {
  return MakeEntry<ActuatorCommandOptions>(ActuatorCommand(), [](const ActuatorCommandOptions& o, const RunContext&) {
    return CommandRun{.summary = RunActuator(o)};
  });
}

}  // namespace famvr::commands
