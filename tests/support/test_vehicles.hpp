#pragma once
// Vehicles for the controller tests (the data/ presets are the config branch's business).
#include "flemc/model/vehicle.hpp"

namespace flemc::testing {

/// The default vehicle: the RotorS hummingbird (+ layout, 0.17 m arm).
inline Vehicle hummingbird() { return Vehicle{}; }

inline Vehicle quadX() {
  Vehicle v;
  v.name = "quad_x";
  v.rotors = makeRotorLayout(RotorLayout::kX, 0.17);
  v.rotor_speed_min_rad_s = 100.0;
  return v;
}

}  // namespace flemc::testing
