# flemc simulate experiments/identification/simulate-hover-wind.yaml -o out/sim
# 60 s hover of the hummingbird with an initial error and a constant wind, sensors at the
# noise levels used throughout the identification experiment (position 2 mm, gyro 0.005 rad/s, accelerometer 0.05 m/s^2).
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  hover: {position: [0.0, 0.0, 1.0], yaw: 0.0, duration: 60.0}
  scenarios:
    - name: excite
      duration: 60.0
      physics_rate: 1000.0
      controller_rate: 200.0
      initial_error: {position: [0.5, -0.5, 0.3], velocity: [0.5, 0.0, -0.3]}
      wind:
        mean: [1.0, 0.5, 0.0]

      sensors:
        position: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 3
