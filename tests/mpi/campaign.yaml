# tests/mpi: 150 runs of two controllers (batches of 64 per rank: uneven over 2 and 3 ranks).
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  hover: {position: [0, 0, 1], duration: 2}
  scenarios:
    - name: calm
    - name: noisy
      sensors: {position: {noise: 0.002}}
campaign:
  runs: 150
  threads: 2
  checkpoint_every: 64
  scenario: noisy
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.8, upper: 1.2}
    wind_speed: {distribution: normal, mean: 3, sigma: 1, lower: 0, upper: 6}
