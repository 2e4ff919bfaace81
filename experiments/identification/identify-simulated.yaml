# Identify the vehicle back from a log of `flemc simulate` (canonical flight-log CSV: rotor
# speeds and their commands, accelerometer, gyro, position, velocity, attitude).
#   flemc simulate <config> -o out/sim
#   flemc identify experiments/identification/identify-simulated.yaml -o out/identify-sim
# The prior is deliberately the hummingbird preset; the simulated truth may differ from it.
vehicle: hummingbird
identify:
  log: ../../out/sim/excite/fl_emc/log.csv  # from simulate-hover-wind.yaml
  airborne: {min_altitude: -1.0}   # a simulated flight starts in the air
  thrust_terms: [2]                # k_f Omega^2
  drag_axes: xyz
  accel_bias: true
  wind: true                       # constant wind (the simulation has one)
  motor_lag: true                  # tau up/down from commanded vs measured rotor speeds
  specific_force_noise: 0.05       # the experiment's accelerometer noise [m/s^2]
  velocity_noise: 0.01
  rotational: true
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
