# The robust-tuning distribution of hummingbird.yaml as a campaign (the same vehicle, reference,
# sensors and uncertainty; 256 runs): latency_share.sh flies it as written, with the unstated
# latency removed, and with FL-EMC stating 2 ms, to measure how much of the error no gain can
# remove without knowing the latency.
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 6, duration: 10}
  scenarios:
    - name: noisy
      metrics_start: 2
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      wind:
        turbulence: {length_scale: 10}
campaign:
  runs: 256
  seed: 3
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    inertia_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    thrust_coefficient_scale: {distribution: normal, mean: 1.0, sigma: 0.05, lower: 0.9, upper: 1.1}
    rotor_lag_scale: {distribution: log_normal, mean: 1.0, sigma: 0.25, lower: 0.6, upper: 1.6}
    unstated_latency: {distribution: uniform, lower: 0.0, upper: 0.005}
    sensor_noise_scale: {distribution: log_normal, mean: 1.0, sigma: 0.3, lower: 0.5, upper: 2.0}
    wind_speed: {distribution: uniform, lower: 0.0, upper: 6.0}
    turbulence_intensity: {distribution: fixed, value: 0.1}
    initial_position_error: {distribution: uniform, lower: 0.0, upper: 0.05}
