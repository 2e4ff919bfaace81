# As simulate-hover-wind.yaml plus Gauss-Markov turbulence and three gusts: unmodelled by
# identify (constant wind only), shown to make the horizontal drag unidentifiable (at its bound).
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
        turbulence: {intensity: [1.5, 1.5, 0.8], length_scale: 10.0}
        gusts:
          - {start: 10.0, duration: 2.0, amplitude: [4.0, 0.0, 1.0]}
          - {start: 25.0, duration: 1.5, amplitude: [0.0, -4.0, -1.0]}
          - {start: 40.0, duration: 1.0, amplitude: [-3.0, 3.0, 1.5]}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 3
