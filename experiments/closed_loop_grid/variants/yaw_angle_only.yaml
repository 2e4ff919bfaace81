# The yaw channel corrected by the attitude sensor's heading only (no gyro rate).
fl_emc: {yaw_measurements: angle}
