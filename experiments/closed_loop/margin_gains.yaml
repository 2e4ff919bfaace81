# FL-EMC gains with more margin against a lighter truth than the defaults: horizontal and
# vertical control 1.0 Hz (default 1.2), predictor 3 Hz (default 5). A lighter truth (mass and
# inertia -15 %) raises the horizontal loop gain by ~1.38 (the controller divides by its own,
# smaller zeta and the torque acts on less inertia); with the 12.5/25 ms rotor lag the default
# design then limit-cycles against the rotor limits. Passed with --gains (run.sh).
fl_emc:
  horizontal: {control: {bandwidth: 1.0}, predictor: {bandwidth: 3.0}}
  vertical: {control: {bandwidth: 1.0}, predictor: {bandwidth: 3.0}}
