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

# Closed loop: FL-EMC beside the SE(3) baseline on the plan above (no reference key: the plan:
# section is planned), in wind with turbulence, on a truth that is heavier and has more inertia
# than the vehicle the controllers are built with, through noisy sensors at their own rates.
# The first scenario's FL-EMC log (out/sim/windy_mismatch/fl_emc/log.csv) is what `flemc
# identify` fits in the demo. `flemc simulate data/configs/demo.yaml -o out/sim`.
simulation:
  controllers: [fl_emc, se3]
  scenarios:
    - name: windy_mismatch
      mismatch: {mass_scale: 1.15, inertia_scale: 1.15}
      wind:
        mean: [2.0, 1.0, 0.0]                        # m/s
        turbulence: {intensity: [0.5, 0.5, 0.25], length_scale: 10}
      sensors:
        position: {noise: 0.002}                     # m
        attitude: {noise: 0.002}                     # rad
        gyro: {noise: 0.005}                         # rad/s
        accelerometer: {noise: 0.05}                 # m/s^2
      seed: 1
    - name: gusty_heavy
      mismatch: {mass_scale: 1.2, inertia_scale: 0.85, com_offset: [0.005, -0.005, 0.0]}
      wind:
        mean: [-3.0, 0.0, 0.0]
        turbulence: {intensity: [0.8, 0.8, 0.4], length_scale: 10}
        gusts: [{start: 4.0, duration: 1.5, amplitude: [0.0, 3.0, 0.0]}]
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005, bias: [0.002, -0.001, 0.0]}
        accelerometer: {noise: 0.05}
      seed: 2

# Auto-tune on a small budget: FL-EMC and SE(3), each from the controller section's
# values (the defaults), searched by CRS2 then polished by BOBYQA against the plan above in three
# training scenarios, and reported on two held-out validation scenarios (other seeds, winds and
# mismatches). About 15 s on the 2-core dev machine; `flemc tune data/configs/demo.yaml -o
# out/tune` writes gains.yaml (a controller: section `flemc simulate` can use), history.csv and
# summary.yaml. The reference is the plan: section (scenario duration 0 = the plan's duration).
tune:
  controllers: [fl_emc, se3]
  algorithm: GN_CRS2_LM
  local_algorithm: LN_BOBYQA
  max_evaluations: 150     # per controller, the initial design included
  max_wall_time: 900       # s per controller: a safety limit far above any machine's need
                           # (1.5 s here, ~2 min in a sanitizer build): the evaluation budget
                           # is the reproducible stop; reaching this limit fails the run
  seed: 1
  aggregate: mean
  cost: {position: 10, yaw: 1, effort: 0, saturation: 1}
  parameters:
    fl_emc:   # bandwidths [Hz] of the control law and state predictor per channel group
      - {name: horizontal.control.bandwidth, lower: 0.3, upper: 2.5}
      - {name: horizontal.predictor.bandwidth, lower: 1, upper: 20}
      - {name: vertical.control.bandwidth, lower: 0.3, upper: 2.5}
      - {name: vertical.predictor.bandwidth, lower: 1, upper: 20}
      - {name: yaw.control.bandwidth, lower: 0.3, upper: 5}
      - {name: yaw.predictor.bandwidth, lower: 1, upper: 20}
    se3: []   # empty: the default set (kx, kv, kR, kOmega, ki) in its default bounds
  training:
    - name: wind_east
      wind:
        mean: [2, 0, 0]
        turbulence: {intensity: [0.3, 0.3, 0.15], length_scale: 10}
      mismatch: {mass_scale: 1.1, inertia_scale: 1.1}
      sensors: &demo_noise
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 11
    - name: wind_north
      wind:
        mean: [0, 2, 0]
        turbulence: {intensity: [0.3, 0.3, 0.15], length_scale: 10}
      mismatch: {mass_scale: 0.9, inertia_scale: 0.9}
      sensors: *demo_noise
      seed: 12
    - name: calm_heavy
      mismatch: {mass_scale: 1.15}
      sensors: *demo_noise
      seed: 13
  validation:
    - name: wind_west_v
      wind:
        mean: [-2.5, 0.5, 0]
        turbulence: {intensity: [0.4, 0.4, 0.2], length_scale: 10}
      mismatch: {mass_scale: 1.12, inertia_scale: 1.05}
      sensors: *demo_noise
      seed: 21
    - name: gusty_light_v
      wind:
        mean: [1, 1, 0]
        turbulence: {intensity: [0.6, 0.6, 0.3], length_scale: 5}
      mismatch: {mass_scale: 0.85}
      sensors: *demo_noise
      seed: 23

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
