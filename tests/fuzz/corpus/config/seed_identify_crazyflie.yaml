# flemc identify data/configs/identify-crazyflie.yaml -o out/identify-crazyflie
# Real Crazyflie 2.1 log (data/logs/crazyflie-motor_E8_log00.csv, see data/logs/README.md).
# The onboard Kalman estimator logs world-frame acceleration in g without gravity, roll and yaw
# in degrees and no pitch, so only the vertical axis is fitted. The thrust map is a quadratic in
# the 16-bit PWM duty scaled by battery voltage.
vehicle: crazyflie
identify:
  log: ../logs/crazyflie-motor_E8_log00.csv
  columns:
    time: {columns: [t_s]}
    position: {columns: [stateEstimate.x, stateEstimate.y, stateEstimate.z]}
    velocity: {columns: [stateEstimate.vx, stateEstimate.vy, stateEstimate.vz]}
    acceleration_world: {columns: [stateEstimate.ax, stateEstimate.ay, stateEstimate.az], unit: g}
    attitude: {columns: [stateEstimate.roll, "0", stateEstimate.yaw], unit: deg}
    attitude_form: euler_zyx
    rotor_input: {columns: [pwm.m1_pwm, pwm.m2_pwm, pwm.m3_pwm, pwm.m4_pwm], unit: pwm_u16}
    rotor_input_kind: command
    battery_voltage: {columns: [pm.vbatMV], unit: mV}
  airborne: {min_altitude: 0.1, min_thrust_fraction: 0.3, margin: 0.2}
  thrust_terms: [1, 2]
  battery_scaling: true
  drag_axes: z
  accel_bias: false
  residual_axes: z
  output_error: false
  rotational: false
  validation: {mode: fraction, fit_fraction: 0.7}
