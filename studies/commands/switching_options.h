#pragma once
// The flag of the hysteresis switching rule (docs/model.md section 12, X1-X3), shared by
// simulate, control-map and transition-map.

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>

namespace famvr::commands {

/// A finite h with 0 <= h < 1 (the band is a fraction of F_max).
inline CLI::Validator HysteresisRange() {
  return CLI::Validator(
      [](const std::string& text) {
        char* end = nullptr;
        const double h = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(h >= 0.0 && h < 1.0)) {
          return "the hysteresis band is a fraction of F_max, 0 <= h < 1, got " + text;
        }
        return std::string();
      },
      "0 <= h < 1");
}

}  // namespace famvr::commands
