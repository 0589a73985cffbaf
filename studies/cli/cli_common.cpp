#include "studies/cli/cli_common.h"

#include "core/recruitment.h"
#include "studies/io/install_paths.h"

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
        std::size_t used = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
          return "expected a number, got \"" + text + "\"";
        }
        if (used != text.size()) return "expected a number, got \"" + text + "\"";
        if (!std::isfinite(x)) return "expected a finite number, got \"" + text + "\"";
        if (!ok(x)) return "must be " + description + ", got " + text;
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

void AddBundleMapOptions(CLI::App* cmd, std::string* actuator_file, double* strain, double* psys_kPa, int* units,
                         int min_units, double* c_SF) {
  cmd->add_option("--actuator", *actuator_file, "actuator file (JSON), the true plant")->capture_default_str();
  if (strain != nullptr) {
    cmd->add_option("--strain", *strain, "strain eps of the bundle")->check(Between(-1.0, 1.0))->capture_default_str();
  }
  cmd->add_option("--psys-kPa", *psys_kPa, "supply pressure P_sys [kPa]")
      ->check(GreaterThan(0.0))
      ->capture_default_str();
  cmd->add_option("--units", *units, "MUs per bundle N")
      ->check(CLI::Range(min_units, kMaxUnitsPerBundle))
      ->capture_default_str();
  cmd->add_option("--c-sf", *c_SF, "chatter safety factor c_SF on the controller's free-strain fit")
      ->check(GreaterThan(0.0))
      ->capture_default_str();
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace famvr::cli
