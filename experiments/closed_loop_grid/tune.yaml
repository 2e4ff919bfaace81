# Closed-loop grid: the tuned column. FL-EMC, INDI and SE(3), each tuned from its defaults by
# GN_CRS2_LM then LN_BOBYQA on three scenarios spread over the grid's range (other seeds than
# the grid), on the grid's figure-eight. run.sh flies the whole grid again with the gains.yaml
# this writes:
#   flemc tune experiments/closed_loop_grid/tune.yaml -o out/closed_loop_grid/tune
vehicle: hummingbird
simulation:
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.0, 1.0, 0], period: 7, duration: 15}
tune:
  controllers: [fl_emc, se3, indi]
  algorithm: GN_CRS2_LM
  local_algorithm: LN_BOBYQA
  max_evaluations: 120
  seed: 1
  aggregate: mean
  cost: {position: 10, yaw: 1, effort: 0, saturation: 1}
  parameters:
    fl_emc:
      - {name: horizontal.control.bandwidth, lower: 0.3, upper: 2.5}
      - {name: horizontal.predictor.bandwidth, lower: 1, upper: 20}
      - {name: vertical.control.bandwidth, lower: 0.3, upper: 2.5}
      - {name: vertical.predictor.bandwidth, lower: 1, upper: 20}
      - {name: yaw.control.bandwidth, lower: 0.3, upper: 5}
      - {name: yaw.predictor.bandwidth, lower: 1, upper: 20}
    se3: []
  training:
    - name: wind2_mismatch0
      metrics_start: 3
      wind: {mean: [2, 0, 0], turbulence: {intensity: [0.3, 0.3, 0.15], length_scale: 10}}
      sensors: &noisy
        position: {noise: 0.002}
        attitude: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 101
    - name: wind4_mismatch15
      metrics_start: 3
      mismatch: {mass_scale: 1.15, inertia_scale: 1.15}
      wind: {mean: [0, 4, 0], turbulence: {intensity: [0.6, 0.6, 0.3], length_scale: 10}}
      sensors: *noisy
      seed: 102
    - name: wind8_mismatch30
      metrics_start: 3
      mismatch: {mass_scale: 1.30, inertia_scale: 1.30}
      wind: {mean: [-8, 0, 0], turbulence: {intensity: [1.2, 1.2, 0.6], length_scale: 10}}
      sensors: *noisy
      seed: 103
