# flemc plan experiments/excitation/plan-crazyflie.yaml -o out/excitation/crazyflie/plan
# 30 s identification manoeuvre for the crazyflie preset (the nominal model: the identify prior)
# around a hover point 1.5 m up, within the default plan limits.
vehicle: crazyflie
plan:
  mode: excitation
  excitation:
    center: [0.0, 0.0, 1.5]
    duration: 30.0
    ramp: 2.0
    min_frequency: 0.05
    max_frequency: 1.0
    amplitude: [2.0, 2.0, 0.5]
    yaw_amplitude: 0.5
    specific_force_noise: 0.05       # the simulated accelerometer noise [m/s^2]
    information_rate: 50.0
