# Identification of the training flight (run.sh passes its log with --log). As
# experiments/identification/identify-simulated.yaml: the prior is the hummingbird preset.
vehicle: hummingbird
identify:
  airborne: {min_altitude: -1.0}   # a simulated flight starts in the air
  thrust_terms: [2]
  drag_axes: xyz
  accel_bias: true
  wind: true                       # the constant part of the wind
  motor_lag: true
  specific_force_noise: 0.05       # the accelerometer noise [m/s^2]
  velocity_noise: 0.01
  rotational: true
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
