# The identify settings of experiments/identification/identify-figure-eight.yaml, for both logs
# (run.sh sets the vehicle, the prior, with a copy of this file).
vehicle: hummingbird
identify:
  airborne: {min_altitude: -1.0}   # a simulated flight starts in the air
  thrust_terms: [2]                # k_f Omega^2
  drag_axes: xyz
  accel_bias: true
  wind: true
  motor_lag: true
  specific_force_noise: 0.05
  velocity_noise: 0.01
  rotational: true
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
