# A check of data/configs/demo.yaml's identify: section on a flight like the demo's (wind with
# turbulence, a 10 % heavier truth, sensor noise, sensors at their default rates):
#   flemc simulate experiments/identification/simulate-demo-check.yaml -o out/demo-check
#   flemc identify data/configs/demo.yaml --log out/demo-check/windy/fl_emc/log.csv -o out/demo-check/identify
vehicle: hummingbird
simulation:
  controllers: [fl_emc]
  figure_eight: {center: [0.0, 0.0, 1.0], amplitude: [2.0, 1.0, 0.0], period: 6.0, duration: 30.0}
  scenarios:
    - name: windy
      duration: 30.0
      wind:
        mean: [1.5, -0.5, 0.0]
        turbulence: {intensity: [0.5, 0.5, 0.2], length_scale: 10.0}
      mismatch: {mass_scale: 1.1}
      sensors:
        position: {noise: 0.002}
        gyro: {noise: 0.005}
        accelerometer: {noise: 0.05}
      seed: 11
