# flemc demo: the configuration `flemc demo` runs by default.
# `flemc config --defaults` lists every key with its default; `flemc config --check FILE`
# validates a file and prints the resolved vehicle.

# The AscTec Hummingbird preset (data/vehicles/hummingbird.yaml). A preset can be overridden:
#   vehicle: {preset: hummingbird, mass: 0.75}
vehicle: hummingbird

# A 3-D flight through 8 waypoints with the nose turning at every waypoint. Time allocation by
# ipopt: the fastest minimum-snap trajectory that keeps every limit below (and the vehicle's
# thrust and torque limits) at every instant. `flemc plan data/configs/demo.yaml -o out/plan`.
plan:
  waypoints:
    - [0.0, 0.0, 1.0]
    - [2.0, 1.0, 1.5]
    - [4.0, 0.0, 1.2]
    - [4.0, 3.0, 2.0]
    - [2.0, 2.0, 1.0]
    - [0.0, 3.0, 1.5]
    - [-1.0, 1.5, 1.2]
    - [0.0, 0.0, 1.0]
  yaw:
    mode: waypoints
    values: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]   # psi [rad], each step the short way
  time_allocation:
    method: ipopt
    objective: time
  limits:
    max_velocity: 3.0        # m/s
    max_acceleration: 5.0    # m/s^2
    max_tilt: 0.5            # rad
    max_body_rate_xy: 4.0    # rad/s
    max_body_rate_z: 1.5     # rad/s
  sample_rate_hz: 100

# Identification from the demo's own simulated flight. `flemc demo` runs
#   flemc identify data/configs/demo.yaml --log D/simulate/<scenario>/fl_emc/log.csv \
#       -o D/identify
# so `log` is left out here. The canonical log of `flemc simulate` carries commanded and actual
# rotor speeds [rad/s], the measured gyro and accelerometer, position, velocity and attitude.
# The vehicle above is the prior. A log determines forces per unit mass: with a mass mismatch
# in the simulation, vehicle.yaml holds k_f and the roll/pitch inertia at the prior's mass
# (k_f/m and J/m are the truth's), a vehicle that flies the same.
identify:
  airborne: {min_altitude: -1.0}   # a simulated flight starts in the air: no take-off to cut
  thrust_terms: [2]                # k_f Omega^2 from the rotor speeds
  drag_axes: xyz                   # linear rotor drag D = diag(dx, dy, dz)
  accel_bias: true
  wind: true                       # a constant wind; turbulence and gusts are left as residual
  motor_lag: true                  # tau up/down from commanded vs actual rotor speeds
  specific_force_noise: 0.05       # accelerometer noise [m/s^2] (residual scale)
  velocity_noise: 0.01             # [m/s]
  loss: huber                      # gusts and turbulence: outliers for a constant-wind model
  rotational: true                 # inertia diagonal from gyro and rotor speeds
  validation: {mode: fraction, fit_fraction: 0.7, open_loop_horizon: 0.5}
