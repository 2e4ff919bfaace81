# Closed-loop grid 2: FL-EMC design variants on three scenarios (SE(3) with its default gains
# beside them for scale). Each variant is a gains file in variants/ passed with --gains, so the
# scenarios stay identical across variants (same seeds, same wind draws).
#   flemc simulate experiments/closed_loop_grid/variants.yaml \
#       --gains experiments/closed_loop_grid/variants/order2.yaml -o out/closed_loop_grid/order2
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  write_logs: false
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 7, duration: 15}
  scenarios:
    - name: calm_noisy                 # nominal truth, realistic sensor noise
      metrics_start: 3
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 1
    - name: wind4_mismatch15           # 4 m/s wind + turbulence, truth 15 % heavier
      metrics_start: 3
      mismatch: {mass_scale: 1.15, inertia_scale: 1.15}
      wind: {mean: [4, 0, 0], turbulence: {intensity: [0.6, 0.6, 0.3], length_scale: 10}}
      sensors: *noisy
      seed: 2
    - name: wind8_mismatch30           # the grid's corner: 8 m/s, 30 % heavier
      metrics_start: 3
      mismatch: {mass_scale: 1.3, inertia_scale: 1.3}
      wind: {mean: [8, 0, 0], turbulence: {intensity: [1.2, 1.2, 0.6], length_scale: 10}}
      sensors: *noisy
      seed: 3
