#include "studies/cli/cli_common.h"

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

namespace famvr::cli {

std::string DataPath(const std::string& file_name) { return DataDirectoryOrHint() + "/" + file_name; }

namespace {
CLI::Validator NumberCheck(std::string description, std::function<bool(double)> ok) {
  return CLI::Validator(
      [ok, description](std::string& text) -> std::string {
        double x = 0.0;
        const std::string problem = DecimalNumberProblem(text, &x);
        if (!problem.empty()) return problem;
        if (!ok(x)) return "must be " + description + ", got " + PrintableText(text);
        return std::string();
      },
      description);
}
std::string Text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

CLI::Validator Finite() {
  return NumberCheck("finite", [](double) { return true; });
}
CLI::Validator AtLeast(double lo) {
  return NumberCheck(">= " + Text(lo), [lo](double x) { return x >= lo; });
}
CLI::Validator GreaterThan(double lo) {
  return NumberCheck("> " + Text(lo), [lo](double x) { return x > lo; });
}
CLI::Validator Between(double lo, double hi) {
  return NumberCheck("between " + Text(lo) + " and " + Text(hi) + " (exclusive)",
                     [lo, hi](double x) { return x > lo && x < hi; });
}

CLI::Validator InRange(const NumericRange& range) {
  return NumberCheck(range.Text(), [range](double x) { return range.Contains(x); });
}

void ApplyPlainNumberChecks(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) ApplyPlainNumberChecks(*sub);
  for (CLI::Option* option : app.get_options()) {
    if (option->get_expected_min() == 0) continue;  // a flag
    // get_type_name() is the type and the validators' descriptions, e.g. "INT:INT in [1 - 8]".
    const std::string full_type = option->get_type_name();
    const std::string type = full_type.substr(0, full_type.find(':'));
    if (type == "INT" || type == "UINT") {
      const bool is_unsigned = type == "UINT";
      option->check(CLI::Validator(
          [is_unsigned](std::string& text) {
            long long x = 0;
            std::string problem = DecimalIntegerProblem(text, &x);
            if (problem.empty() && is_unsigned && x < 0) problem = "must be >= 0, got " + PrintableText(text);
            return problem;
          },
          "", "decimal integer"));
    } else if (type == "FLOAT") {
      option->check(CLI::Validator([](std::string& text) { return DecimalNumberProblem(text); }, "", "decimal number"));
    }
  }
}

void AddBundleMapOptions(CLI::App* cmd, std::string* actuator_file, double* strain, double* psys_kPa, int* units,
                         int min_units, double* c_SF) {
  cmd->add_option("--actuator", *actuator_file, "actuator file (JSON), the true plant")->capture_default_str();
  if (strain != nullptr) {
    cmd->add_option("--strain", *strain, "strain eps of the bundle")
        ->check(Between(ActuatorGeometry::kMinStrain, ActuatorGeometry::kMaxStrain))
        ->capture_default_str();
  }
  cmd->add_option("--psys-kPa", *psys_kPa, "supply pressure P_sys [kPa]")
      ->check(InRange(kPressureKPa))
      ->capture_default_str();
  cmd->add_option("--units", *units, "MUs per bundle N")
      ->check(CLI::Range(min_units, kMaxUnitsPerBundle))
      ->capture_default_str();
  cmd->add_option("--c-sf", *c_SF, "chatter safety factor c_SF on the controller's free-strain fit")
      ->check(InRange(ranges::kModelScale))
      ->capture_default_str();
}

void AddBundleFileOption(CLI::App* cmd, std::string* bundle_file) {
  cmd->add_option("--bundle", *bundle_file,
                  "bundle file (JSON) listing the MUs, {\"units\": [{\"actuator\": FILE, \"count\": N}, ...], "
                  "\"order\": \"listed\"|\"size\"} (docs/model.md section 16); replaces --actuator and --units");
}

BundleList LoadMapBundle(const std::string& bundle_file, double p_sys_pa, double strain, int min_units, int* units) {
  if (bundle_file.empty()) return {};
  BundleList list = LoadBundleFile(bundle_file, p_sys_pa);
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

nlohmann::json MapBundleJson(const std::string& bundle_file) {
  return {{"file", bundle_file}, {"contents", ReadJsonFile(bundle_file)}};
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace famvr::cli
