#include "studies/commands/command_common.h"

#include "studies/io/json_fields.h"

#include "studies/io/number_format.h"

#include "studies/io/study_file.h"

#include "core/recruitment.h"
#include "studies/io/input_file.h"
#include "studies/io/install_paths.h"
#include "studies/io/numeric_field.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace famvr::commands {

std::string DataPath(const std::string& file_name) { return DataDirectoryOrHint() + "/" + file_name; }

BundleList LoadMapBundle(const std::string& bundle_file, double p_sys_pa, double strain, int min_units,
                         std::optional<int>* units) {
  if (bundle_file.empty()) return {};
  BundleList list = LoadBundleFile(bundle_file, p_sys_pa);
  if (!list.listed()) return list;  // only a mounting (docs/model.md section 17): --actuator's MUs
  if (units->has_value()) {         // never ignored (issue 29)
    throw InputError("--units " + std::to_string(**units) + " / --bundle " + bundle_file + ": the bundle lists its " +
                     std::to_string(list.units.units()) + " MUs, which give N; remove --units");
  }
  if (list.units.units() < min_units) {
    throw InputError("--bundle " + bundle_file + ": lists " + std::to_string(list.units.units()) +
                     " MUs; a bundle needs " + std::to_string(min_units) + " or more MUs to recruit");
  }
  if (std::isfinite(strain)) {
    bool produces = false;
    for (int g = 0; g < list.units.group_count(); ++g) {
      produces = produces || strain < list.units.group(g).actuator.FreeStrain(p_sys_pa);
    }
    if (!produces) {
      throw InputError("--strain " + FormatNumber(strain) + " / --bundle " + bundle_file +
                       ": no listed MU produces force there up to P_sys (eps >= eps_fit(P_sys), E26)");
    }
  }
  *units = list.units.units();
  return list;
}

MapInputs LoadMapInputs(const std::string& actuator_file, const std::string& bundle_file, double psys_kPa,
                        double strain, int min_units, std::optional<int>* units) {
  MapInputs in{LoadActuatorFile(actuator_file), psys_kPa * 1e3, {}};
  in.bundle = LoadMapBundle(bundle_file, in.p_sys_pa, strain, min_units, units);
  if (!units->has_value()) *units = kDefaultMapUnits;
  ValidateSupplyPressure(in.data, in.p_sys_pa, "--psys-kPa");
  if (std::isfinite(strain)) {
    if (!in.bundle.listed()) ValidateStrainInsideBraid(in.data.actuator, strain, "--strain");
    for (int g = 0; g < in.bundle.units.group_count(); ++g) {
      ValidateStrainInsideBraid(in.bundle.units.group(g).actuator, strain, "--strain / --bundle " + bundle_file);
    }
  }
  if (!in.bundle.listed() && std::isfinite(strain)) {
    ValidateStrainBelowFreeStrain(in.data, in.p_sys_pa, strain, "--strain / --psys-kPa");
  }
  const std::string warning = NetForceMonotoneWarning(in.data.actuator, in.p_sys_pa);
  if (!warning.empty()) std::cerr << "famvr: warning: " << actuator_file << ": " << warning << "\n";
  return in;
}

nlohmann::json MapBundleJson(const std::string& bundle_file) {
  return {{"file", bundle_file}, {"contents", ReadJsonFile(bundle_file)}};
}

}  // namespace famvr::commands
