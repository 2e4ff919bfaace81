# Flies the gains train_validate.yaml tuned (out/tuning/train_validate/gains.yaml, written by
# run.sh) through its validation scenarios with `flemc simulate`: run.sh checks that the RMS
# position errors equal those in the tune's summary.yaml bit for bit (gains.yaml loads as the
# controller: section, and the tuner's cost is the simulator's).
#   flemc simulate experiments/tuning/simulate_tuned.yaml -o out/tuning/simulate_tuned
vehicle: hummingbird
controller: ../../out/tuning/train_validate/gains.yaml   # relative to this file's folder
simulation:
  controllers: [fl_emc, se3]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 6, duration: 6}
  scenarios:
    - name: wind_west_v
      wind:
        mean: [-2.5, 0.5, 0]
        turbulence: {intensity: [0.4, 0.4, 0.2], length_scale: 10}
      mismatch: {mass_scale: 1.12, inertia_scale: 1.05}
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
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
