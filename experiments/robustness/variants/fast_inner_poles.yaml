# FL-EMC with two of the x/y/z control poles faster than the default's four at 0.8 Hz: 0.8, 0.8,
# 1.2, 1.2 Hz (the faster pair mostly sets how quickly the tilt follows, as an inner loop
# would). Complementary eigenvalues are per control step: gamma = 1 - exp(-2 pi f T) at the
# grid's 500 Hz. On the crazyflie they replace its derived 0.55 Hz too.
fl_emc:
  horizontal: {control: {complementary_eigenvalues: [0.010003, 0.010003, 0.014967, 0.014967]}}
  vertical: {control: {complementary_eigenvalues: [0.010003, 0.010003, 0.014967, 0.014967]}}
