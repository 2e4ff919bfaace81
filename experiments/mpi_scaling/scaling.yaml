# experiments/mpi_scaling: one robust tune whose every candidate flies 1024 draws (a 5 s hover
# each), 6 evaluations, one thread per rank, so R ranks share each candidate's scenarios.
vehicle: hummingbird
simulation:
  hover: {position: [0, 0, 1], duration: 5}
tune:
  controllers: [se3]
  max_evaluations: 6
  aggregate: cvar
  cvar_share: 0.1
  threads: 1
  checkpoint_every: 1000
  training: [{name: base}]
  uncertainty:
    mass_scale: {distribution: uniform, lower: 0.9, upper: 1.1}
    wind_speed: {distribution: uniform, lower: 0, upper: 3}
  draws: 1024
  validation_draws: 2
