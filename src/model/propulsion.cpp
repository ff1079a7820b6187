// Rotary-wing propulsion power (Zeng, Xu, Zhang 2019, eq. 12; the paper's P(V)):
//
//   P(V) = P0 (1 + 3 V^2 / U^2)                                  blade profile
//        + Pi (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2)  induced
//        + 1/2 d0 rho s A V^3                                     parasite (fuselage drag)
//
// With Table I: P(5 m/s) = 215.836 W and P(0) = P0 + Pi = 235.9 W.

#include "uavsim/model/propulsion.hpp"

#include <cmath>

namespace uavsim {

double propulsion_power_w(const RotaryWingParams& p, double speed_mps) {
  const double v2 = speed_mps * speed_mps;
  const double v0_2 = p.mean_induced_velocity_mps * p.mean_induced_velocity_mps;
  const double blade_profile_w = p.blade_profile_power_w * (1.0 + 3.0 * v2 / (p.tip_speed_mps * p.tip_speed_mps));
  const double induced_w = p.induced_power_w * std::sqrt(std::sqrt(1.0 + v2 * v2 / (4.0 * v0_2 * v0_2)) - v2 / (2.0 * v0_2));
  const double parasite_w = 0.5 * p.fuselage_drag_ratio * p.air_density_kgpm3 * p.rotor_solidity *
                            p.rotor_disc_area_m2 * v2 * speed_mps;
  return blade_profile_w + induced_w + parasite_w;
}

}  // namespace uavsim
