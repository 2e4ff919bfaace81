# Held-out windy hovers, flown with the default FL-EMC design and with the design from the
# identified disturbance model (run.sh adds controller.fl_emc.disturbance_model for the latter).
# Four conditions, three seeds each (none is the training flight's 101); metrics from 5 s on,
# after the initial error has settled. Sensors as in train.yaml.
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  hover: {position: [0.0, 0.0, 1.0], yaw: 0.0, duration: 30.0}
  write_logs: false
  scenarios:
    # coloured: turbulence as in the training flight: 10 m length scale, correlation time 4.5 s
    - name: coloured-201
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 1.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 10.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 201
    - name: coloured-202
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 1.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 10.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 202
    - name: coloured-203
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 1.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 10.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 203
    # slow: slow turbulence: 40 m length scale in 1.1 m/s of mean wind, correlation time 36 s
    - name: slow-201
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [1.0, 0.5, 0.0]
        turbulence: {intensity: [1.5, 1.5, 0.5], length_scale: 40.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 201
    - name: slow-202
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [1.0, 0.5, 0.0]
        turbulence: {intensity: [1.5, 1.5, 0.5], length_scale: 40.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 202
    - name: slow-203
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [1.0, 0.5, 0.0]
        turbulence: {intensity: [1.5, 1.5, 0.5], length_scale: 40.0}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 203
    # near_white: near-white turbulence: 0.02 m length scale at the 1 m/s floor, correlation time 20 ms
    - name: near_white-201
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [0.0, 0.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 0.02}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 201
    - name: near_white-202
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [0.0, 0.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 0.02}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 202
    - name: near_white-203
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [0.0, 0.0, 0.0]
        turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: 0.02}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 203
    # gusts: mean wind, light turbulence and three 1 - cos gusts
    - name: gusts-201
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 0.0, 0.0]
        turbulence: {intensity: [0.3, 0.3, 0.1], length_scale: 10.0}
        gusts:
          - {start: 8.0, duration: 2.0, amplitude: [3.0, 0.0, 0.5]}
          - {start: 16.0, duration: 1.5, amplitude: [0.0, -3.0, -0.5]}
          - {start: 24.0, duration: 1.0, amplitude: [-2.0, 2.0, 1.0]}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 201
    - name: gusts-202
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 0.0, 0.0]
        turbulence: {intensity: [0.3, 0.3, 0.1], length_scale: 10.0}
        gusts:
          - {start: 8.0, duration: 2.0, amplitude: [3.0, 0.0, 0.5]}
          - {start: 16.0, duration: 1.5, amplitude: [0.0, -3.0, -0.5]}
          - {start: 24.0, duration: 1.0, amplitude: [-2.0, 2.0, 1.0]}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 202
    - name: gusts-203
      duration: 30.0
      physics_rate: 1000.0
      controller_rate: 200.0
      metrics_start: 5.0
      initial_error: {position: [0.1, -0.1, 0.05]}
      wind:
        mean: [2.0, 0.0, 0.0]
        turbulence: {intensity: [0.3, 0.3, 0.1], length_scale: 10.0}
        gusts:
          - {start: 8.0, duration: 2.0, amplitude: [3.0, 0.0, 0.5]}
          - {start: 16.0, duration: 1.5, amplitude: [0.0, -3.0, -0.5]}
          - {start: 24.0, duration: 1.0, amplitude: [-2.0, 2.0, 1.0]}
      sensors:
        position: {rate: 200.0, noise: 0.002}
        attitude: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 203
