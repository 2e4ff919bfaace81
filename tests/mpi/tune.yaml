# tests/mpi: a robust tune small enough for seconds: 5 training draws (uneven over 2 and 3
# ranks), 4 validation draws, a safety gate of 7 draws (split over the ranks too), 2 threads
# per rank.
vehicle: hummingbird
simulation:
  hover: {position: [0, 0, 1], duration: 2}
tune:
  controllers: [se3]
  max_evaluations: 14
  aggregate: cvar
  cvar_share: 0.5
  threads: 2
  checkpoint_every: 3
  training: [{name: base}]
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.9, upper: 1.1}
    wind_speed: {distribution: uniform, lower: 0, upper: 3}
  draws: 5
  validation_draws: 2
  gate_draws: 7
