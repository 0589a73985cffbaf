#pragma once
// Numbers in JSON and CSV outputs that may be undefined (an efficiency with no energy drawn,
// an index with no variance): JSON has no NaN, so they are written as null; CSV cells as "nan".

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "studies/io/number_format.h"

namespace famvr {

/// x, or null when x is NaN or infinite.
template <typename Json = nlohmann::ordered_json>
Json NumberOrNull(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}

/// FormatNumber(x), or "nan" when x is NaN or infinite.
inline std::string FiniteNumberText(double x) { return std::isfinite(x) ? FormatNumber(x) : "nan"; }

}  // namespace famvr
