#pragma once
// A sensor node's battery as a linear energy source (in the manner of ns-3's BasicEnergySource): the
// residual energy falls by the integral of the drawn power over time,
//
//   E(t) = E(t_u) - P (t - t_u)        for t >= t_u, the last change of power, until E reaches 0,
//
// and the node dies at the instant t_d = t_u + E(t_u) / P. The power is piecewise constant (sensing
// between uploads, transmitting during one), so bringing the battery up to date at each change of power
// ("lazy" integration: nothing happens in between) makes E(t) and t_d exact.
//
// Defaults, for a TelosB-class mote on two AA cells (one place for them; docs/dynamics.md cites them):
// capacity 2 x 1.5 V x 2.5 Ah = 27 kJ; sensing with the MCU active, TI MSP430F1611 at 1.8 mA and 3 V =
// 5.4 mW; transmitting with a TI CC2420 radio at 0 dBm, 17.4 mA at 3 V = 52.2 mW (datasheets).

#include <cmath>
#include <limits>

namespace uavsim {

/// Energy parameters of a sensor node.
struct NodeEnergyParams {
  double capacity_j = 27000.0;   ///< full charge
  double idle_power_w = 0.0054;  ///< drawn while sensing, between uploads
  double tx_power_w = 0.0522;    ///< drawn while uploading
  double initial_j = std::numeric_limits<double>::quiet_NaN();  ///< charge at the start (NaN: full)

  /// The charge at the start, resolving NaN to a full battery.
  double initial_charge_j() const { return std::isnan(initial_j) ? capacity_j : initial_j; }
};

/// A node's battery: residual energy, drained at a piecewise-constant power (lazy integration), and the
/// exact instant it empties.
class NodeBattery {
 public:
  /// A battery holding `params.initial_charge_j()` at `now_s`, drawing the idle power.
  explicit NodeBattery(const NodeEnergyParams& params, double now_s = 0.0)
      : capacity_j_(params.capacity_j), residual_j_(params.initial_charge_j()), power_w_(params.idle_power_w),
        last_update_s_(now_s), died_at_s_(residual_j_ > 0.0 ? kNever : now_s) {}

  /// Integrates up to `now_s` at the power drawn so far, then draws `power_w` from `now_s` on.
  void set_power(double now_s, double power_w) {
    update(now_s);
    power_w_ = power_w;
  }

  /// Residual energy at `now_s` (not before the last update), in joules; 0 once dead.
  double residual_j(double now_s) {
    update(now_s);
    return residual_j_;
  }

  /// Residual energy as a fraction of the capacity.
  double residual_fraction(double now_s) { return residual_j(now_s) / capacity_j_; }

  /// When the battery empties at the power drawn now: the past instant it died, or a future one if it
  /// keeps this power (infinity if it draws nothing).
  double death_time_s() const {
    if (died_at_s_ != kNever) return died_at_s_;
    return power_w_ > 0.0 ? last_update_s_ + residual_j_ / power_w_ : kNever;
  }

  /// Whether it still holds energy at `now_s`.
  bool alive(double now_s) const { return now_s < death_time_s(); }

  double capacity_j() const { return capacity_j_; }  ///< energy when full
  double power_w() const { return power_w_; }        ///< power drawn now

  static constexpr double kNever = std::numeric_limits<double>::infinity();  ///< a death that never comes

 private:
  void update(double now_s) {
    if (now_s < last_update_s_) now_s = last_update_s_;  // clock rounding: time never runs back
    if (died_at_s_ == kNever) {
      const double death_s = death_time_s();
      if (now_s >= death_s) {
        died_at_s_ = death_s;
        residual_j_ = 0.0;
      } else {
        residual_j_ -= power_w_ * (now_s - last_update_s_);
      }
    }
    last_update_s_ = now_s;
  }

  double capacity_j_;
  double residual_j_;
  double power_w_;
  double last_update_s_;
  double died_at_s_;
};

}  // namespace uavsim
