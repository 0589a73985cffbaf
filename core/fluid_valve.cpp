#include "core/fluid_valve.h"

namespace famvr {

std::string_view FluidName(FluidModel fluid) { return fluid == FluidModel::kAir ? "air" : "incompressible"; }

std::string_view ValveName(ValveModel valve) {
  switch (valve) {
    case ValveModel::kIdeal:
      return "ideal";
    case ValveModel::kFirstOrder:
      return "first_order";
    case ValveModel::kIso6358:
      return "iso6358";
  }
  return "unknown";
}

std::optional<FluidModel> ParseFluid(std::string_view name) {
  if (name == "incompressible") return FluidModel::kIncompressible;
  if (name == "air") return FluidModel::kAir;
  return std::nullopt;
}

std::optional<ValveModel> ParseValve(std::string_view name) {
  if (name == "ideal") return ValveModel::kIdeal;
  if (name == "first_order") return ValveModel::kFirstOrder;
  if (name == "iso6358") return ValveModel::kIso6358;
  return std::nullopt;
}

}  // namespace famvr
