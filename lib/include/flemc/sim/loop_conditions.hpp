#pragma once
// What a simulation scenario means for the FL-EMC design's linear pre-check: the loop conditions
// (sensor rates and latencies, rotor lag, plant gains) of a scenario.

#include "flemc/control/fl_emc_design.hpp"
#include "flemc/model/vehicle.hpp"
#include "flemc/sim/scenario.hpp"

namespace flemc {

/// True horizontal command effectiveness / modelled: the roll/pitch torque's k_f / J, times
/// k_f / m when the controller has no accelerometer to measure the truth's thrust per mass.
double horizontalPlantGain(double thrust_coefficient_scale, double inertia_scale,
                           double mass_scale, bool accelerometer);

/// The conditions of a simulation scenario for a controller built on `nominal`: its sensor
/// rates and latencies, the truth's mean rotor lag (up and down), and plant gains from the
/// mismatch (horizontal: horizontalPlantGain, vertical k_f/m, yaw k_m/J scales).
FlEmcLoopConditions loopConditionsFromScenario(const Scenario& scenario, const Vehicle& nominal);

}  // namespace flemc
