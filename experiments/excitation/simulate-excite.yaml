# flemc simulate experiments/excitation/simulate-excite.yaml --trajectory PLAN/trajectory.yaml \
#     -o out/excitation/VEHICLE/sim-excite      (run.sh sets the vehicle with a copy of this file)
# The designed manoeuvre flown by FL-EMC in the conditions of
# experiments/identification/simulate-figure-eight.yaml: constant wind, the simulated truth
# differs from the preset (k_f x 1.05, inertia x 1.15, rotor drag x 1.3, motor lag x 1.2), the
# sensor noise of the identification goal, logged at 200 Hz; 30 s.
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  scenarios:
    - name: excite
      duration: 30.0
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
