# The training flight: 60 s hover of the hummingbird in a mean wind with Gauss-Markov turbulence
# (length scale 10 m: correlation time 10 m / 2.2 m/s = 4.5 s, a coloured disturbance) and the
# sensor noise of the identification experiment. Its log is what `flemc identify` fits.
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  hover: {position: [0.0, 0.0, 1.0], yaw: 0.0, duration: 60.0}
  scenarios:
    - name: train
      duration: 60.0
      physics_rate: 1000.0
      controller_rate: 200.0
      initial_error: {position: [0.3, -0.3, 0.2], velocity: [0.3, 0.0, -0.2]}
      wind:
        mean: [2.0, 1.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 10.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 101
