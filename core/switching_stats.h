#pragma once
// Recruitment switching statistics of a simulation (docs/model.md section 10):
// state changes, reversals and the chatter flag.

#include <array>
#include <string_view>
#include <vector>

namespace famvr {

enum class BundleSide { kPlus, kMinus };
inline std::string_view BundleSideName(BundleSide side) { return side == BundleSide::kPlus ? "plus" : "minus"; }

/// One change of a bundle's recruitment state n at sample time t.
struct Transition {
  BundleSide bundle = BundleSide::kPlus;
  double t_s = 0.0;
  int from = 0;
  int to = 0;
};

/// Chatter: 4 or more reversals within any 0.1 s window (docs/model.md section 10).
inline constexpr int kChatterReversals = 4;
inline constexpr double kChatterWindowS = 0.1;

/// Counts the state changes of one bundle. The state at the first observation
/// is the initial state, not a change; a reversal is a change whose direction
/// is opposite to the previous change's. The window is closed: reversals at
/// t_1 <= ... <= t_4 with t_4 - t_1 <= 0.1 s (1e-9 relative slack for sample
/// times k Ts) are chatter. Fixed-size state: observing never allocates.
class SwitchCounter {
 public:
  /// Records the state n at sample time t; returns true when n changed.
  bool Observe(double t_s, int state) {
    if (!started_) {
      started_ = true;
      state_ = max_state_ = state;
      return false;
    }
    if (state == state_) return false;
    const int direction = state > state_ ? 1 : -1;
    ++switches_;
    if (last_direction_ != 0 && direction != last_direction_) RecordReversal(t_s);
    last_direction_ = direction;
    state_ = state;
    if (state > max_state_) max_state_ = state;
    return true;
  }
  int state() const { return state_; }
  int switches() const { return switches_; }
  int reversals() const { return reversals_; }
  bool chatter() const { return chatter_; }
  int max_state() const { return max_state_; }

 private:
  void RecordReversal(double t_s) {
    ++reversals_;
    // recent_[0..2]: times of the previous kChatterReversals - 1 reversals, oldest first.
    if (recent_count_ == kChatterReversals - 1) {
      if (t_s - recent_[0] <= kChatterWindowS * (1.0 + 1e-9)) chatter_ = true;
      for (int i = 0; i + 1 < recent_count_; ++i) recent_[i] = recent_[i + 1];
      recent_[recent_count_ - 1] = t_s;
    } else {
      recent_[recent_count_++] = t_s;
    }
  }

  bool started_ = false;
  int state_ = 0;
  int max_state_ = 0;
  int last_direction_ = 0;
  int switches_ = 0;
  int reversals_ = 0;
  bool chatter_ = false;
  std::array<double, kChatterReversals - 1> recent_{};
  int recent_count_ = 0;
};

/// Both bundles' counters and the list of transitions in time order.
struct SwitchingStats {
  SwitchCounter plus;
  SwitchCounter minus;
  std::vector<Transition> transitions;  ///< grows only when a state changes

  void Observe(double t_s, int n_plus, int n_minus) {
    const int plus_before = plus.state(), minus_before = minus.state();
    if (plus.Observe(t_s, n_plus)) transitions.push_back({BundleSide::kPlus, t_s, plus_before, n_plus});
    if (minus.Observe(t_s, n_minus)) transitions.push_back({BundleSide::kMinus, t_s, minus_before, n_minus});
  }
  bool chatter() const { return plus.chatter() || minus.chatter(); }
};

}  // namespace famvr
