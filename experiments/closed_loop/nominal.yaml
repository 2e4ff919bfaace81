# Closed-loop experiment 1: nominal tracking of the demo trajectory.
# The reference is the plan: section of data/configs/demo.yaml, planned by `flemc plan` and
# read back from its trajectory.yaml (run.sh does both):
#   flemc plan data/configs/demo.yaml -o out/closed_loop/plan
#   flemc simulate experiments/closed_loop/nominal.yaml \
#       --trajectory out/closed_loop/plan/trajectory.yaml -o out/closed_loop/nominal
# No noise, no wind, no rotor drag, instantaneous rotors, controller model = truth: FL-EMC must
# track the flat reference below 1 mm RMS (flat map, planner and controller agree). The second
# scenario adds the hummingbird's real motor lag (12.5 ms up, 25 ms down), which the controller
# does not model.
vehicle: hummingbird
simulation:
  controllers: [fl_emc, se3, indi]
  scenarios:
    - name: nominal
      mismatch: {motor_time_constant_scale: 0, rotor_drag_scale: 0}
    - name: nominal_motor_lag
      mismatch: {rotor_drag_scale: 0}
