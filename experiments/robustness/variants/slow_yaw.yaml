# FL-EMC with the yaw control bandwidth at 0.8 Hz instead of 2 Hz.
fl_emc:
  yaw: {control: {bandwidth: 0.8}}
