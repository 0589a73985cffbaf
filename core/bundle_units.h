#pragma once
// The motor units of one bundle in recruitment order (docs/model.md section 16): groups of
// identical MUs, each group with its own actuator (same l0; r0, alpha0 and the fits may
// differ). N identical MUs (E20-E25) are the one-group case. Fixed capacity: copying a
// bundle never allocates, so the simulator holds its bundles by value.

#include <array>
#include <optional>
#include <string_view>

#include "core/actuator.h"
#include "core/controller_model.h"

namespace famvr {

/// Largest number of MUs per bundle the engine supports.
constexpr int kMaxUnitsPerBundle = 16;

/// F_max,g = F_c,g(P_sys, eps) of each MU group at one strain (E22, X20); a group buckled
/// at P_sys has capacity 0. Only the bundle's first group_count() entries are set (the
/// simulation step fills one per sample: no zeroing of the rest).
struct UnitCapacities {
  std::array<double, kMaxUnitsPerBundle> max_unit_force_n;  ///< per group, in recruitment order
  /// F_c,g(0, eps) = -R_c,g(0, eps) of a vented MU of each group (X27); set only when the
  /// controller models the resistance (BundleModel::resistive).
  std::array<double, kMaxUnitsPerBundle> vented_unit_force_n;
};

/// How a bundle's MUs are mounted (docs/model.md section 17): fixed to both end plates (a
/// compressed MU resists, X25) or on inextensible tendons (they go slack: R = 0, the study).
enum class BundleMounting { kFixedEnd, kTendon };
std::string_view MountingName(BundleMounting mounting);  ///< "fixed_end", "tendon"
std::optional<BundleMounting> ParseMounting(std::string_view name);

/// `count` identical MUs of one actuator.
struct UnitGroup {
  Actuator actuator;
  int count = 0;
};

/// Recruitment order of a listed bundle (docs/model.md section 16): as listed, or by size,
/// ascending F_max at eps = 0 of the controller's model (Henneman's size principle).
enum class RecruitmentOrder { kListed, kSize };
std::string_view RecruitmentOrderName(RecruitmentOrder order);  ///< "listed", "size"
std::optional<RecruitmentOrder> ParseRecruitmentOrder(std::string_view name);

/// The MUs of a bundle: groups in recruitment order; MU i (0-based) belongs to the group
/// whose range [GroupStart(g), GroupStart(g) + count) holds i.
class BundleUnits {
 public:
  BundleUnits() = default;
  /// N identical MUs of `actuator` (E20-E25). Throws std::invalid_argument unless 1 <= N <= kMaxUnitsPerBundle.
  BundleUnits(const Actuator& actuator, int units);

  /// Appends `count` MUs of `actuator`. Throws std::invalid_argument for count < 1 or more
  /// than kMaxUnitsPerBundle MUs in all.
  void Add(const Actuator& actuator, int count);

  int units() const { return start_[group_count_]; }  ///< N
  int group_count() const { return group_count_; }
  bool empty() const { return group_count_ == 0; }
  const UnitGroup& group(int g) const { return groups_[g]; }
  int GroupStart(int g) const { return start_[g]; }
  /// The group of MU i (0 <= i < N).
  int GroupOfUnit(int i) const {
    int g = 0;
    while (g + 1 < group_count_ && start_[g + 1] <= i) ++g;
    return g;
  }
  const Actuator& UnitActuator(int i) const { return groups_[GroupOfUnit(i)].actuator; }
  /// Replaces group g's actuator (same count; the adaptive law's rescaled models, X38).
  void SetGroupActuator(int g, const Actuator& actuator) { groups_[g].actuator = actuator; }

 private:
  std::array<UnitGroup, kMaxUnitsPerBundle> groups_{};
  std::array<int, kMaxUnitsPerBundle + 1> start_{};
  int group_count_ = 0;
};

/// The group order that recruits by size: a stable sort of the groups by ascending
/// F_c,g(P_sys, 0) of `controller_units` (equal sizes keep the listed order). order[j] is
/// the listed index of the j-th group to recruit.
std::array<int, kMaxUnitsPerBundle> SizeOrder(const BundleUnits& controller_units, double supply_pressure_pa);

/// `units` with its groups taken in `order` (order[j]: listed index of the j-th group).
BundleUnits Reordered(const BundleUnits& units, const std::array<int, kMaxUnitsPerBundle>& order);

/// Each group's actuator replaced by the controller's model of it (section 7, the same
/// scales for every MU).
BundleUnits ControllerModels(const BundleUnits& truth, const ControllerModelSpec& spec);

/// A bundle's MU list as a study gives it (section 16); no units: N identical MUs of the
/// study's actuator (E20-E25).
struct BundleList {
  BundleUnits units;
  RecruitmentOrder order = RecruitmentOrder::kListed;
  /// Section 17: fixed-end (the actuators' resistive blocks apply, X25) or tendon (R = 0 for
  /// the plant and the controller: the study's model, whatever the actuator files say).
  BundleMounting mounting = BundleMounting::kFixedEnd;
  bool listed() const { return !units.empty(); }
};

/// A bundle's true MUs and the controller's models of them, both in recruitment order.
struct OrderedBundle {
  BundleUnits truth;
  BundleUnits model;
};

/// `units` with every actuator's resistive block removed (R = 0: a tendon mounting).
BundleUnits WithoutResistance(const BundleUnits& units);

/// Builds the controller's models of `truth` and puts both in `order` (size order: by the
/// controller models' F_max at eps = 0, docs/model.md section 16).
OrderedBundle OrderBundle(const BundleUnits& truth, const ControllerModelSpec& spec, RecruitmentOrder order,
                          double supply_pressure_pa);

}  // namespace famvr
