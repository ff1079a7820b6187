#pragma once
// A sensor node's battery as a linear energy source (in the manner of ns-3's BasicEnergySource): the
// residual energy falls by the integral of the drawn power over time. The power is piecewise constant
// (idle or sensing between uploads, transmitting during one), so the integral is exact when the battery is
// brought up to date at each change of power ("lazy" integration: nothing happens between changes).

namespace uavsim {

/// Energy parameters of a sensor node.
struct NodeEnergyParams {
  double capacity_j = 27000.0;    ///< two AA cells: 2 x 1.5 V x 2.5 Ah = 27 kJ
  double idle_power_w = 0.0054;   ///< MCU active and sensing, TelosB-class mote: 1.8 mA at 3 V
  double tx_power_w = 0.0522;     ///< CC2420-class radio transmitting at 0 dBm: 17.4 mA at 3 V
};

/// A node's battery: residual energy, drained at a piecewise-constant power (lazy integration).
class NodeBattery {
 public:
  /// Full, drawing the idle power from `now_s` on.
  explicit NodeBattery(const NodeEnergyParams& params, double now_s = 0.0)
      : capacity_j_(params.capacity_j), residual_j_(params.capacity_j), power_w_(params.idle_power_w),
        last_update_s_(now_s) {}

  /// Integrates up to `now_s` at the power drawn so far, then draws `power_w` from `now_s` on.
  void set_power(double now_s, double power_w) {
    update(now_s);
    power_w_ = power_w;
  }

  /// Residual energy at `now_s` (>= the last update), in joules; never below zero.
  double residual_j(double now_s) {
    update(now_s);
    return residual_j_;
  }

  double capacity_j() const { return capacity_j_; }  ///< energy when full

 private:
  void update(double now_s) {
    residual_j_ -= power_w_ * (now_s - last_update_s_);
    if (residual_j_ < 0.0) residual_j_ = 0.0;
    last_update_s_ = now_s;
  }

  double capacity_j_;
  double residual_j_;
  double power_w_;
  double last_update_s_;
};

}  // namespace uavsim
