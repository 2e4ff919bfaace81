# FL-EMC with the x/y/z control bandwidth at 0.5 Hz (the default derives 0.8 Hz, 0.55 Hz on the
# crazyflie) and the yaw control at 0.8 Hz.
fl_emc:
  horizontal: {control: {bandwidth: 0.5}}
  vertical: {control: {bandwidth: 0.5}}
  yaw: {control: {bandwidth: 0.8}}
