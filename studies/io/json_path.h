#pragma once
// Fields of a JSON study addressed by a dotted path ("trajectory.duration_s",
// "controller.c_SF", "scheme"), as the sweep space names them (issue 6). A decimal segment
// indexes an existing array entry ("bundle.units.0.count", "bundle.units.1.actuator.r0_m":
// the listed MUs of docs/model.md section 16).

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace famvr {

/// Splits "a.b.c" into {"a", "b", "c"}. Throws InputError for an empty path or
/// an empty segment ("a..b", ".a", "a."), naming the path.
std::vector<std::string> SplitJsonPath(std::string_view path);

/// The value at `path` inside `root`, or nullptr when a segment is missing or
/// an intermediate value is not an object.
const nlohmann::json* FindJsonPath(const nlohmann::json& root, std::string_view path);

/// The value at `path`; throws InputError naming the path and the first missing
/// segment (or the non-object value in the way).
const nlohmann::json& GetJsonPath(const nlohmann::json& root, std::string_view path);

/// Sets the value at `path`, creating missing intermediate objects. Throws
/// InputError when `root` or an intermediate value exists but is not an object
/// (e.g. setting "trajectory.duration_s.x" where duration_s is a number).
void SetJsonPath(nlohmann::json& root, std::string_view path, nlohmann::json value);

}  // namespace famvr
