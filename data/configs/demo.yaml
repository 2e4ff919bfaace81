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
