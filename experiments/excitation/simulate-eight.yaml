# The baseline: 60 s of the figure-eight of experiments/identification/simulate-figure-eight.yaml
# (2 m x 1 m, 6 s per loop) in the same conditions as simulate-excite.yaml (run.sh sets the
# vehicle with a copy of this file).
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  figure_eight: {center: [0.0, 0.0, 1.5], amplitude: [2.0, 1.0, 0.0], period: 6.0, duration: 60.0}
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
