vehicle: iris
plan:
  waypoints: [[0, 0, 1], [1, 0, 1], [1, 1, 1]]
  sample_rate_hz: 1e7
