#include "core/bundle_units.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace famvr {

std::string_view RecruitmentOrderName(RecruitmentOrder order) {
  return order == RecruitmentOrder::kSize ? "size" : "listed";
}

std::optional<RecruitmentOrder> ParseRecruitmentOrder(std::string_view name) {
  if (name == "listed") return RecruitmentOrder::kListed;
  if (name == "size") return RecruitmentOrder::kSize;
  return std::nullopt;
}

std::string_view MountingName(BundleMounting mounting) {
  return mounting == BundleMounting::kTendon ? "tendon" : "fixed_end";
}

std::optional<BundleMounting> ParseMounting(std::string_view name) {
  if (name == "fixed_end") return BundleMounting::kFixedEnd;
  if (name == "tendon") return BundleMounting::kTendon;
  return std::nullopt;
}

BundleUnits WithoutResistance(const BundleUnits& units) {
  BundleUnits out;
  for (int g = 0; g < units.group_count(); ++g)
    out.Add(units.group(g).actuator.WithoutResistance(), units.group(g).count);
  return out;
}

BundleUnits::BundleUnits(const Actuator& actuator, int units) { Add(actuator, units); }

void BundleUnits::Add(const Actuator& actuator, int count) {
  if (count < 1) throw std::invalid_argument("a bundle's MU group needs count >= 1, got " + std::to_string(count));
  if (units() + count > kMaxUnitsPerBundle || group_count_ >= kMaxUnitsPerBundle) {
    throw std::invalid_argument("a bundle holds at most " + std::to_string(kMaxUnitsPerBundle) + " MUs, got " +
                                std::to_string(units() + count));
  }
  groups_[group_count_] = UnitGroup{actuator, count};
  start_[group_count_ + 1] = start_[group_count_] + count;
  ++group_count_;
}

std::array<int, kMaxUnitsPerBundle> SizeOrder(const BundleUnits& controller_units, double supply_pressure_pa) {
  std::array<int, kMaxUnitsPerBundle> order{};
  std::iota(order.begin(), order.end(), 0);
  std::array<double, kMaxUnitsPerBundle> size{};
  for (int g = 0; g < controller_units.group_count(); ++g) {
    size[g] = controller_units.group(g).actuator.MaxForce(supply_pressure_pa, 0.0);  // F_max at eps = 0
  }
  std::stable_sort(order.begin(), order.begin() + controller_units.group_count(),
                   [&size](int x, int y) { return size[x] < size[y]; });
  return order;
}

BundleUnits Reordered(const BundleUnits& units, const std::array<int, kMaxUnitsPerBundle>& order) {
  BundleUnits out;
  for (int j = 0; j < units.group_count(); ++j) out.Add(units.group(order[j]).actuator, units.group(order[j]).count);
  return out;
}

BundleUnits ControllerModels(const BundleUnits& truth, const ControllerModelSpec& spec) {
  BundleUnits out;
  for (int g = 0; g < truth.group_count(); ++g) {
    out.Add(BuildControllerModel(truth.group(g).actuator, spec), truth.group(g).count);
  }
  return out;
}

OrderedBundle OrderBundle(const BundleUnits& truth, const ControllerModelSpec& spec, RecruitmentOrder order,
                          double supply_pressure_pa) {
  OrderedBundle bundle{truth, ControllerModels(truth, spec)};
  if (order == RecruitmentOrder::kSize) {
    const std::array<int, kMaxUnitsPerBundle> by_size = SizeOrder(bundle.model, supply_pressure_pa);
    bundle.truth = Reordered(bundle.truth, by_size);
    bundle.model = Reordered(bundle.model, by_size);
  }
  return bundle;
}

}  // namespace famvr
