#pragma once
// The UAV's own battery: what limits a mission (the paper's motivation: a DJI S900 stays afloat about 18
// minutes). The default capacity is what the paper's own UAV model spends hovering for 18 minutes:
//
//   capacity = P(0) x 18 min = 235.9 W x 1080 s = 254,772 J (about 70.8 Wh)
//
// (P(V) is below P(0) at every speed under about 24 m/s, so 18 minutes of hover is the
// endurance floor). The UAV never plans a leg after which it could not fly home: before each leg it
// checks that the leg, the hover it may need there and the flight home fit in what is left above the
// reserve; if not, it flies home, swaps its battery and resumes.

#include <limits>

namespace uavsim {

/// The UAV battery's capacity, reserve and swap time.
struct UavBatteryParams {
  double capacity_j = 254772.0;  ///< P(0) x 18 minutes with Table I
  double reserve_j = 0.0;        ///< never planned into: the margin kept on landing
  double swap_time_s = 300.0;    ///< on the ground at the base to swap a battery
};

/// The UAV's battery: what is left of it, and whether a leg still fits.
class UavBattery {
 public:
  /// A full battery.
  explicit UavBattery(const UavBatteryParams& params) : params_(params), remaining_j_(params.capacity_j) {}

  /// Whether `energy_j` more can be spent and still leave the reserve.
  bool can_spend(double energy_j) const { return remaining_j_ - energy_j >= params_.reserve_j; }
  void spend(double energy_j) { remaining_j_ -= energy_j; }  ///< takes `energy_j` out
  /// A fresh battery.
  void swap() { remaining_j_ = params_.capacity_j; }

  double remaining_j() const { return remaining_j_; }              ///< what is left, J
  const UavBatteryParams& params() const { return params_; }  ///< as constructed

 private:
  UavBatteryParams params_;
  double remaining_j_;
};

}  // namespace uavsim
