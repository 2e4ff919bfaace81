# Identify the vehicle back from the figure-eight log of simulate-figure-eight.yaml:
#   flemc simulate experiments/identification/simulate-figure-eight.yaml -o out/sim-eight
#   flemc identify experiments/identification/identify-figure-eight.yaml \
#       --log out/sim-eight/eight/fl_emc/log.csv -o out/identify-eight
# The prior is the hummingbird preset; the simulated truth differs from it (see the simulate
# config), so every bound checks a value the fit had to find.
vehicle: hummingbird
identify:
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
