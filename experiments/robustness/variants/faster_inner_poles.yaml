# As fast_inner_poles.yaml with the faster pair at 2 Hz: 0.8, 0.8, 2, 2 Hz at 500 Hz.
fl_emc:
  horizontal: {control: {complementary_eigenvalues: [0.010003, 0.010003, 0.024820, 0.024820]}}
  vertical: {control: {complementary_eigenvalues: [0.010003, 0.010003, 0.024820, 0.024820]}}
