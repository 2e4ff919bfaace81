# A Monte Carlo campaign (flemc campaign data/configs/campaign.yaml -o out/campaign): FL-EMC,
# SE(3) and INDI at their default gains on 1000 draws of what a user of a roughly known vehicle
# meets: truth mass and inertia within 30 %, rotor lag within a factor of two, k_f within 5 %,
# up to 10 ms of latency nobody stated, sensor noise from half to twice the stated one, wind up
# to 8 m/s from any direction with turbulence, and up to 10 cm of initial error, along a fast
# figure-eight. Every run is reproducible alone: flemc campaign CONFIG --run K -o DIR.
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.5, 1.2, 0], period: 6, duration: 12}
  scenarios:
    - name: noisy
      metrics_start: 2                         # past the initial error's transient
      sensors:
        position: {noise: 0.002}               # m
        attitude: {noise: 0.002}               # rad
        gyro: {noise: 0.005}                   # rad/s
        accelerometer: {noise: 0.05}           # m/s^2
      wind:
        turbulence: {length_scale: 10}
campaign:
  runs: 1000
  seed: 1
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.7, upper: 1.3}
    inertia_scale: {distribution: uniform, lower: 0.7, upper: 1.3}
    thrust_coefficient_scale: {distribution: normal, mean: 1.0, sigma: 0.05, lower: 0.85, upper: 1.15}
    rotor_lag_scale: {distribution: log_normal, mean: 1.0, sigma: 0.35, lower: 0.5, upper: 2.0}
    unstated_latency: {distribution: uniform, lower: 0.0, upper: 0.01}          # s
    sensor_noise_scale: {distribution: log_normal, mean: 1.0, sigma: 0.35, lower: 0.5, upper: 2.0}
    wind_speed: {distribution: uniform, lower: 0.0, upper: 8.0}                 # m/s
    turbulence_intensity: {distribution: fixed, value: 0.1}
    initial_position_error: {distribution: uniform, lower: 0.0, upper: 0.1}     # m
