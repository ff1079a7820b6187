#pragma once
// Propulsion power of a rotary-wing UAV in level flight (Zeng, Xu and Zhang, "Energy minimization for
// wireless communication with rotary-wing UAV", IEEE TWC 18(4), 2019, eq. 12), as used by the paper.
// The equation is written out in src/model/propulsion.cpp.

namespace uavsim {

/// Parameters of P(V). Defaults: the paper's Table I.
struct RotaryWingParams {
  double blade_profile_power_w = 29.4;     ///< P0, blade profile power in hover
  double induced_power_w = 206.5;          ///< Pi, induced power in hover
  double tip_speed_mps = 96.0;             ///< U, tip speed of the rotor blade
  double mean_induced_velocity_mps = 7.5;  ///< v0, mean rotor induced velocity in hover
  double fuselage_drag_ratio = 0.9;        ///< d0
  double air_density_kgpm3 = 1.225;        ///< rho
  double rotor_solidity = 0.1;             ///< s
  double rotor_disc_area_m2 = 0.181;       ///< A
};

/// P(V): propulsion power in watts at horizontal speed `speed_mps` (>= 0). P(0) = P0 + Pi is hover.
double propulsion_power_w(const RotaryWingParams& params, double speed_mps);

}  // namespace uavsim
