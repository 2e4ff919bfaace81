# flemc identify data/configs/identify-iris.yaml -o out/identify-iris
# Gazebo PX4 SITL "iris" log (data/logs/gazebo-iris-quadrotor_model.csv, see data/logs/README.md).
# PX4 SITL maps PWM affinely to rotor speed and the motor model gives thrust ~ speed^2 with a
# loss linear in axial airspeed: a quadratic thrust polynomial in the normalised PWM with the
# axial-inflow loss explains the body-z specific force; linear rotor drag explains x/y.
vehicle: iris
identify:
  log: ../logs/gazebo-iris-quadrotor_model.csv
  columns:
    time: {columns: [timestamp], unit: us}
    velocity: {columns: [vx, vy, vz], frame: ned}
    attitude: {columns: [q0, q1, q2, q3], frame: ned_frd}
    attitude_form: quaternion_wxyz
    body_rate: {columns: [ang_vel_x, ang_vel_y, ang_vel_z], frame: frd}
    specific_force: {columns: [acc_b_x, acc_b_y, acc_b_z], frame: frd}
    angular_acceleration: {columns: [ang_acc_b_x, ang_acc_b_y, ang_acc_b_z], frame: frd}
    rotor_input: {columns: [u0, u1, u2, u3], unit: pwm_us}
    rotor_input_kind: command
    landed: {columns: [landed]}
  thrust_terms: [0, 1, 2]
  axial_inflow_loss: true
  drag_axes: xyz
  accel_bias: true
  motor_lag: true
  # The log's vertical excitation is all in its first 40 %: interleaved blocks validate on
  # representative data (a fraction split would validate on level flight only).
  validation: {mode: blocks, block: 2.0, validate_every: 3, open_loop_horizon: 0.5}
