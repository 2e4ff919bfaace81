# flemc demo on a small budget for the CLI test: every stage of data/configs/demo.yaml, with a
# short plan, one simulated scenario, a handful of tuning evaluations and a short log to
# identify from, so the whole pipeline runs in seconds (also under the sanitizers).
vehicle: hummingbird

plan:
  waypoints:
    - [0.0, 0.0, 1.0]
    - [1.5, 0.8, 1.4]
    - [3.0, 0.0, 1.0]
  yaw: {mode: waypoints, values: [0.0, 0.6, 1.2]}
  time_allocation: {method: heuristic}
  limits: {max_velocity: 2.0, max_acceleration: 3.0}

simulation:
  controllers: [fl_emc, se3]
  scenarios:
    - name: windy
      mismatch: {mass_scale: 1.1, inertia_scale: 1.1}
      wind: {mean: [1.0, 0.5, 0.0]}
      sensors: &noise
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 1

tune:
  controllers: [fl_emc, se3]
  algorithm: GN_CRS2_LM
  local_algorithm: LN_BOBYQA
  max_evaluations: 6
  threads: 1
  seed: 1
  parameters:
    fl_emc:
      - {name: horizontal.control.bandwidth, lower: 0.3, upper: 2.5}
      - {name: vertical.control.bandwidth, lower: 0.3, upper: 2.5}
    se3: []
  training:
    - {name: train, wind: {mean: [1.0, 0.0, 0.0]}, sensors: *noise, seed: 11}
  validation:
    - {name: check, wind: {mean: [0.0, 1.0, 0.0]}, sensors: *noise, seed: 21}

identify:
  airborne: {min_altitude: -1.0}
  thrust_terms: [2]
  drag_axes: xyz
  motor_lag: true
  rotational: true
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
  # So short a flight (3.3 s) excites the thrust, not the horizontal drag: the horizontal
  # held-out fit would be no better than hovering, and identify would refuse the result.
  residual_axes: z
  min_airborne: 3.0  # the 5 s default would refuse the flight outright
