# Closed-loop experiment 1: nominal tracking (issue 4, "Quality").
# No noise, no wind, no rotor drag, instantaneous rotors, controller model = truth: FL-EMC must
# track the flat reference below 1 mm RMS (flat map and controller agree). The second scenario
# adds the hummingbird's real motor lag (12.5 ms up, 25 ms down), which the controller does not
# model. The reference is an aggressive analytic figure-eight (4.4 m/s peak, 40 deg peak tilt).
#   flemc simulate experiments/closed_loop/nominal.yaml -o out/closed_loop/nominal
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3]
  figure_eight: {center: [0, 0, 1.5], amplitude: [2.5, 1.2, 0], period: 5, duration: 15}
  scenarios:
    - name: nominal
      mismatch: {motor_time_constant_scale: 0, rotor_drag_scale: 0}
    - name: nominal_motor_lag
      mismatch: {rotor_drag_scale: 0}
