# Position + accelerometer-derived acceleration + gyro-derived jerk.
fl_emc: {position_measurements: position_acceleration_jerk}
