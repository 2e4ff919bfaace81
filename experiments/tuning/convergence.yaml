# Tuning convergence per NLopt global algorithm: FL-EMC from the poor initial design of
# train_validate.yaml on its training scenarios, the global stage only (no local polish), so the
# history's best_cost column shows how fast each algorithm finds good designs. run.sh swaps the
# algorithm: line for GN_CRS2_LM, GN_ISRES, GN_DIRECT_L and GN_ESCH.
#   flemc tune experiments/tuning/convergence.yaml -o out/tuning/convergence
vehicle: hummingbird
simulation:
  # A moderate figure-eight (about 2.3 m/s peak speed): the reference every scenario tracks.
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 6, duration: 6}
tune:
  controllers: [fl_emc]
  algorithm: GN_CRS2_LM
  local_algorithm: none
  max_evaluations: 150
  max_wall_time: 600
  global_fraction: 0.7
  seed: 1
  aggregate: mean
  cost: {position: 10, yaw: 1, effort: 0, saturation: 1}
  parameters:
    # The poor initial design: every loop several times slower than its default, still stable.
    fl_emc:
      - {name: horizontal.control.bandwidth, lower: 0.1, upper: 3, initial: 0.25}
      - {name: horizontal.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
      - {name: vertical.control.bandwidth, lower: 0.1, upper: 3, initial: 0.25}
      - {name: vertical.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
      - {name: yaw.control.bandwidth, lower: 0.1, upper: 5, initial: 0.3}
      - {name: yaw.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
  training:
    - name: wind_east
      wind:
        mean: [2, 0, 0]
        turbulence: {intensity: [0.3, 0.3, 0.15], length_scale: 10}
      mismatch: {mass_scale: 1.1, inertia_scale: 1.1}
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      initial_error: {position: [0.2, -0.1, 0.1]}
      seed: 11
    - name: wind_north
      wind:
        mean: [0, 2, 0]
        turbulence: {intensity: [0.3, 0.3, 0.15], length_scale: 10}
      mismatch: {mass_scale: 0.9, inertia_scale: 0.9}
      sensors: *noisy
      seed: 12
    - name: calm_heavy
      mismatch: {mass_scale: 1.15}
      sensors: *noisy
      initial_error: {position: [-0.1, 0.2, 0]}
      seed: 13
