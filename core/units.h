#pragma once
// Angle unit conversions shared by the core and the studies (inputs and outputs in degrees,
// the model in radians).

#include <numbers>

namespace famvr {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  ///< degrees per radian
inline constexpr double kDegToRad = std::numbers::pi / 180.0;  ///< radians per degree

}  // namespace famvr
