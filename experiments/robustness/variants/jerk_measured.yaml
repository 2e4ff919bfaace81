# FL-EMC with the jerk measured too (gyro x thrust), so the accelerometer corrects only [a] and
# the jerk output corrects [s d].
fl_emc:
  position_measurements: position_acceleration_jerk
