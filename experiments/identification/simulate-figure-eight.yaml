# flemc simulate experiments/identification/simulate-figure-eight.yaml -o out/sim-eight
# 60 s of an exciting flight for identification: the hummingbird flies a figure-eight (2 m x 1 m,
# 6 s per loop: up to 2 m/s and 4.4 m/s^2) in a constant wind, with the sensor
# noise (position 2 mm, gyro 0.005 rad/s, accelerometer 0.05 m/s^2), logged at 200 Hz. The
# simulated truth differs from the hummingbird preset (the prior identify starts from), so a
# fit that returned the prior would fail the bounds:
#   k_f x 1.05, inertia x 1.15, rotor drag x 1.3, motor lag x 1.2.
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  figure_eight: {center: [0.0, 0.0, 1.0], amplitude: [2.0, 1.0, 0.0], period: 6.0, duration: 60.0}
  scenarios:
    - name: eight
      duration: 60.0
      physics_rate: 1000.0
      controller_rate: 200.0
      wind:
        mean: [1.0, 0.5, 0.0]
      mismatch:
        thrust_coefficient_scale: 1.05
        inertia_scale: 1.15
        rotor_drag_scale: 1.3
        motor_time_constant_scale: 1.2
      sensors:
        position: {rate: 200.0, noise: 0.002}
        gyro: {rate: 200.0, noise: 0.005}
        accelerometer: {rate: 200.0, noise: 0.05}
      seed: 7
