# Closed-loop experiment 2: hover with a 20 % mass error in 3 m/s wind plus turbulence
#: FL-EMC position error below 1 cm RMS after the transient (metrics from
# 5 s on). The truth has the hummingbird's rotor drag (0.21 1/s) and motor lag; the controller
# believes the nominal mass. A second pair adds realistic sensor noise, a third makes the truth
# lighter instead of heavier.
#   flemc simulate experiments/closed_loop/hover_wind.yaml -o out/closed_loop/hover_wind
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  hover: {position: [0, 0, 1.5], yaw: 0, duration: 30}
  scenarios:
    - name: heavy_wind
      metrics_start: 5
      mismatch: {mass_scale: 1.2}
      wind:
        mean: [3, 0, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      seed: 1
    - name: heavy_wind_noise
      metrics_start: 5
      mismatch: {mass_scale: 1.2}
      wind:
        mean: [3, 0, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 2
    - name: light_wind_noise
      metrics_start: 5
      mismatch: {mass_scale: 0.8}
      wind:
        mean: [3, 0, 0]
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 3
