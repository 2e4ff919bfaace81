# Closed-loop grid 1: FL-EMC vs INDI vs SE(3) over mean wind 0..8 m/s x model mismatch 0..30 %
# (truth mass and inertia scaled by 1 + mismatch; turbulence 0.15 x the mean wind per
# horizontal axis, realistic sensor noise) on a moderate figure-eight (2.5 m/s peak, 15 s).
# Generated grid; experiments/closed_loop_grid/run.sh writes the table.
#   flemc simulate experiments/closed_loop_grid/wind_mismatch.yaml -o out/closed_loop_grid/wind_mismatch
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  write_logs: false
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 7, duration: 15}
  scenarios:
    - name: wind0_mismatch0
      metrics_start: 3
      mismatch: {mass_scale: 1.00, inertia_scale: 1.00}
      wind: {mean: [0, 0, 0], turbulence: {intensity: [0.00, 0.00, 0.000], length_scale: 10}}
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 1
    - name: wind0_mismatch10
      metrics_start: 3
      mismatch: {mass_scale: 1.10, inertia_scale: 1.10}
      wind: {mean: [0, 0, 0], turbulence: {intensity: [0.00, 0.00, 0.000], length_scale: 10}}
      sensors: *noisy
      seed: 2
    - name: wind0_mismatch20
      metrics_start: 3
      mismatch: {mass_scale: 1.20, inertia_scale: 1.20}
      wind: {mean: [0, 0, 0], turbulence: {intensity: [0.00, 0.00, 0.000], length_scale: 10}}
      sensors: *noisy
      seed: 3
    - name: wind0_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [0, 0, 0], turbulence: {intensity: [0.00, 0.00, 0.000], length_scale: 10}}
      sensors: *noisy
      seed: 4
    - name: wind2_mismatch0
      metrics_start: 3
      mismatch: {mass_scale: 1.00, inertia_scale: 1.00}
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.30, 0.30, 0.150], length_scale: 10}}
      sensors: *noisy
      seed: 11
    - name: wind2_mismatch10
      metrics_start: 3
      mismatch: {mass_scale: 1.10, inertia_scale: 1.10}
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.30, 0.30, 0.150], length_scale: 10}}
      sensors: *noisy
      seed: 12
    - name: wind2_mismatch20
      metrics_start: 3
      mismatch: {mass_scale: 1.20, inertia_scale: 1.20}
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.30, 0.30, 0.150], length_scale: 10}}
      sensors: *noisy
      seed: 13
    - name: wind2_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.30, 0.30, 0.150], length_scale: 10}}
      sensors: *noisy
      seed: 14
    - name: wind4_mismatch0
      metrics_start: 3
      mismatch: {mass_scale: 1.00, inertia_scale: 1.00}
      wind: {mean: [4, 0, 0], turbulence: {intensity: [0.60, 0.60, 0.300], length_scale: 10}}
      sensors: *noisy
      seed: 21
    - name: wind4_mismatch10
      metrics_start: 3
      mismatch: {mass_scale: 1.10, inertia_scale: 1.10}
      wind: {mean: [4, 0, 0], turbulence: {intensity: [0.60, 0.60, 0.300], length_scale: 10}}
      sensors: *noisy
      seed: 22
    - name: wind4_mismatch20
      metrics_start: 3
      mismatch: {mass_scale: 1.20, inertia_scale: 1.20}
      wind: {mean: [4, 0, 0], turbulence: {intensity: [0.60, 0.60, 0.300], length_scale: 10}}
      sensors: *noisy
      seed: 23
    - name: wind4_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [4, 0, 0], turbulence: {intensity: [0.60, 0.60, 0.300], length_scale: 10}}
      sensors: *noisy
      seed: 24
    - name: wind6_mismatch0
      metrics_start: 3
      mismatch: {mass_scale: 1.00, inertia_scale: 1.00}
      wind: {mean: [6, 0, 0], turbulence: {intensity: [0.90, 0.90, 0.450], length_scale: 10}}
      sensors: *noisy
      seed: 31
    - name: wind6_mismatch10
      metrics_start: 3
      mismatch: {mass_scale: 1.10, inertia_scale: 1.10}
      wind: {mean: [6, 0, 0], turbulence: {intensity: [0.90, 0.90, 0.450], length_scale: 10}}
      sensors: *noisy
      seed: 32
    - name: wind6_mismatch20
      metrics_start: 3
      mismatch: {mass_scale: 1.20, inertia_scale: 1.20}
      wind: {mean: [6, 0, 0], turbulence: {intensity: [0.90, 0.90, 0.450], length_scale: 10}}
      sensors: *noisy
      seed: 33
    - name: wind6_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [6, 0, 0], turbulence: {intensity: [0.90, 0.90, 0.450], length_scale: 10}}
      sensors: *noisy
      seed: 34
    - name: wind8_mismatch0
      metrics_start: 3
      mismatch: {mass_scale: 1.00, inertia_scale: 1.00}
      wind: {mean: [8, 0, 0], turbulence: {intensity: [1.20, 1.20, 0.600], length_scale: 10}}
      sensors: *noisy
      seed: 41
    - name: wind8_mismatch10
      metrics_start: 3
      mismatch: {mass_scale: 1.10, inertia_scale: 1.10}
      wind: {mean: [8, 0, 0], turbulence: {intensity: [1.20, 1.20, 0.600], length_scale: 10}}
      sensors: *noisy
      seed: 42
    - name: wind8_mismatch20
      metrics_start: 3
      mismatch: {mass_scale: 1.20, inertia_scale: 1.20}
      wind: {mean: [8, 0, 0], turbulence: {intensity: [1.20, 1.20, 0.600], length_scale: 10}}
      sensors: *noisy
      seed: 43
    - name: wind8_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [8, 0, 0], turbulence: {intensity: [1.20, 1.20, 0.600], length_scale: 10}}
      sensors: *noisy
      seed: 44
