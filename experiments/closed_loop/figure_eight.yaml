# Closed-loop experiment 3: an aggressive figure-eight (4.4 m/s peak speed, 40 deg peak tilt)
# in wind with turbulence, 15 % mass and inertia mismatch and realistic sensor noise (position
# 2 mm, attitude 2 mrad, gyro 5 mrad/s, accelerometer 0.05 m/s^2). Goal: FL-EMC RMS position
# error <= 0.5 x that of SE(3) with its default gains.
# Three seeds and wind directions, so one lucky draw does not decide.
#   flemc simulate experiments/closed_loop/figure_eight.yaml -o out/closed_loop/figure_eight
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.5, 1.2, 0], period: 5, duration: 15}
  scenarios:
    - name: windy_seed1
      mismatch: {mass_scale: 1.15, inertia_scale: 1.15}
      wind:
        mean: [2, 1, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 1
    - name: windy_seed2
      mismatch: {mass_scale: 1.15, inertia_scale: 1.15}
      wind:
        mean: [-2, 1, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors: *noisy
      seed: 2
    - name: windy_seed3
      mismatch: {mass_scale: 0.85, inertia_scale: 0.85}
      wind:
        mean: [0, -3, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors: *noisy
      seed: 3
