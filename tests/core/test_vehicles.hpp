#pragma once
// Vehicles for the controller tests (the data/ presets are the config branch's business).
#include "flemc/core/vehicle.hpp"

namespace flemc::testing {

/// The default (hummingbird-like) parameters on a + layout with a 0.17 m arm.
inline Vehicle hummingbird() {
  Vehicle v;
  v.rotors = makeRotorLayout(RotorLayout::kPlus, 0.17);
  return v;
}

inline Vehicle quadX() {
  Vehicle v;
  v.name = "quad_x";
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_speed_min_rad_s = 100.0;
  return v;
}

}  // namespace flemc::testing
