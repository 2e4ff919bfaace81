# Tuning experiment: from a deliberately poor but stable initial design,
# tune FL-EMC and SE(3) on three training scenarios and report both on three held-out
# validation scenarios (other seeds, wind directions and strengths, mismatches).
#   flemc tune experiments/tuning/train_validate.yaml -o out/tuning/train_validate
# experiments/tuning/run.sh runs it, checks the targets and prints the tables of the README.
vehicle: hummingbird
simulation:
  # A moderate figure-eight (about 2.3 m/s peak speed): the reference every scenario tracks.
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 6, duration: 6}
tune:
  controllers: [fl_emc, se3]
  algorithm: GN_CRS2_LM
  local_algorithm: LN_BOBYQA
  max_evaluations: 300
  max_wall_time: 600
  global_fraction: 0.7
  seed: 1
  aggregate: mean
  cost: {position: 10, yaw: 1, effort: 0, saturation: 1}
  parameters:
    # The poor initial designs: every loop several times slower than its default, still stable.
    fl_emc:
      - {name: horizontal.control.bandwidth, lower: 0.1, upper: 3, initial: 0.25}
      - {name: horizontal.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
      - {name: vertical.control.bandwidth, lower: 0.1, upper: 3, initial: 0.25}
      - {name: vertical.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
      - {name: yaw.control.bandwidth, lower: 0.1, upper: 5, initial: 0.3}
      - {name: yaw.predictor.bandwidth, lower: 0.3, upper: 20, initial: 1.0}
    se3:
      - {name: kx, lower: 1, upper: 400, initial: 3}
      - {name: kv, lower: 0.5, upper: 60, initial: 2}
      - {name: kR, lower: 20, upper: 4000, initial: 60}
      - {name: kOmega, lower: 2, upper: 150, initial: 8}
      - {name: ki, lower: 0.1, upper: 200, initial: 0.3}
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
  validation:
    - name: wind_west_v
      wind:
        mean: [-2.5, 0.5, 0]
        turbulence: {intensity: [0.4, 0.4, 0.2], length_scale: 10}
      mismatch: {mass_scale: 1.12, inertia_scale: 1.05}
      sensors: *noisy
      seed: 21
    - name: wind_south_v
      wind:
        mean: [0.5, -2.5, 0]
        turbulence: {intensity: [0.4, 0.4, 0.2], length_scale: 10}
      mismatch: {mass_scale: 0.92, inertia_scale: 0.95}
      sensors: *noisy
      initial_error: {position: [0.1, 0.2, -0.1]}
      seed: 22
    - name: gusty_light_v
      wind:
        mean: [1, 1, 0]
        turbulence: {intensity: [0.6, 0.6, 0.3], length_scale: 5}
      mismatch: {mass_scale: 0.85}
      sensors: *noisy
      seed: 23
