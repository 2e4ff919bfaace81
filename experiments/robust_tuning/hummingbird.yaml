# Robust tuning on the hummingbird: FL-EMC, SE(3) and INDI each tuned (600 evaluations) on 128 draws of what a user
# of a roughly known vehicle meets (the same 128 for every candidate), scored by their cost ratios
# to the default gains' costs on the same draws (relative_to_initial, max): the first half with no
# training draw worse (strict_share), the second half the mean ratio, from the best so far, as long
# as no training draw gets more than 5 % worse (allowed_regression); validated on 128 independent
# draws and on 128 draws of the distribution widened x1.5.
# experiments/robust_tuning/run.sh runs it (and the other presets' configs, which differ only in
# the vehicle line); run.sh --strict with allowed_regression 0 (every evaluation strict).
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 6, duration: 10}
tune:
  controllers: [fl_emc, se3, indi]
  algorithm: GN_CRS2_LM
  local_algorithm: LN_BOBYQA
  max_evaluations: 600
  max_wall_time: 1800          # s per controller: far above what the budget takes, so the
                               # evaluation budget ends every run and the gains never depend on
                               # the machine's speed
  aggregate: max
  relative_to_initial: true
  allowed_regression: 0.05     # a draw may get 5 % worse than with the defaults; within that
                               # the tuner lowers the mean ratio (a strict max stops wherever
                               # one draw cannot improve)
  strict_share: 0.5            # the first 300 evaluations strict: a random search of either
                               # score alone finds the good region on some presets and misses it
                               # on others; the strict phase's best then seeds the second
  parameters:
    # FL-EMC: the default set (the six bandwidths, default bounds) and the latencies it states:
    # over the drawn unstated latency the best latency to state is not 0.
    fl_emc:
      - {name: horizontal.control.bandwidth, lower: 0.1, upper: 5, scale: log}
      - {name: horizontal.predictor.bandwidth, lower: 0.3, upper: 40, scale: log}
      - {name: vertical.control.bandwidth, lower: 0.1, upper: 5, scale: log}
      - {name: vertical.predictor.bandwidth, lower: 0.3, upper: 40, scale: log}
      - {name: yaw.control.bandwidth, lower: 0.1, upper: 5, scale: log}
      - {name: yaw.predictor.bandwidth, lower: 0.3, upper: 40, scale: log}
      - {name: measurement_latency.position, lower: 0, upper: 0.01, scale: linear}
      - {name: measurement_latency.attitude, lower: 0, upper: 0.01, scale: linear}
    # SE(3) and INDI: their default sets in their default bounds, and the latencies they state,
    # as for FL-EMC.
    se3:
      - {name: kx, lower: 2, upper: 400, scale: log}
      - {name: kv, lower: 0.5, upper: 60, scale: log}
      - {name: kR, lower: 20, upper: 4000, scale: log}
      - {name: kOmega, lower: 2, upper: 150, scale: log}
      - {name: ki, lower: 0.1, upper: 200, scale: log}
      - {name: measurement_latency.position, lower: 0, upper: 0.01, scale: linear}
      - {name: measurement_latency.attitude, lower: 0, upper: 0.01, scale: linear}
    indi:
      - {name: kx, lower: 2, upper: 400, scale: log}
      - {name: kv, lower: 0.5, upper: 60, scale: log}
      - {name: kR, lower: 20, upper: 4000, scale: log}
      - {name: kOmega, lower: 2, upper: 150, scale: log}
      - {name: filter_cutoff, lower: 2, upper: 90, scale: log}
      - {name: measurement_latency.position, lower: 0, upper: 0.01, scale: linear}
      - {name: measurement_latency.attitude, lower: 0, upper: 0.01, scale: linear}
  training:
    - name: noisy
      metrics_start: 2
      sensors:
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      wind:
        turbulence: {length_scale: 10}
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    inertia_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    thrust_coefficient_scale: {distribution: normal, mean: 1.0, sigma: 0.05, lower: 0.9, upper: 1.1}
    rotor_lag_scale: {distribution: log_normal, mean: 1.0, sigma: 0.25, lower: 0.6, upper: 1.6}
    unstated_latency: {distribution: uniform, lower: 0.0, upper: 0.005}
    sensor_noise_scale: {distribution: log_normal, mean: 1.0, sigma: 0.3, lower: 0.5, upper: 2.0}
    wind_speed: {distribution: uniform, lower: 0.0, upper: 6.0}
    turbulence_intensity: {distribution: fixed, value: 0.1}
    initial_position_error: {distribution: uniform, lower: 0.0, upper: 0.05}
  draws: 128
  validation_draws: 128
  gate_draws: 2048             # after the search: wherever the defaults hold on 2048 fresh draws,
                               # the tuned design must hold and stay within 1.2x their RMS, else
                               # it moves back toward the defaults (failures rarer than 1 in 128
                               # the training draws cannot show)
  draw_seed: 7
  shift_widening: 1.5
