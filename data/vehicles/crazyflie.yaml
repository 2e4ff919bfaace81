# Bitcraze Crazyflie 2.x (brushed, stock props).
# Sources:
#   [GPD]  gym-pybullet-drones, gym_pybullet_drones/assets/cf2x.urdf (utiasDSL): mass, inertia,
#          prop positions, kf, km, thrust2weight, drag_coeff_xy/_z
#   [RPY]  RotorPy, rotorpy/vehicles/crazyflie_params.py (spencerfolk): motor time constant tau_m
#   [FW]   crazyflie-firmware power_distribution (force-torque mixer): motor order and spins
# Derived numbers below say how they were computed.
name: crazyflie
mass: 0.027                          # [GPD] base_link mass [kg]
inertia: [1.4e-5, 1.4e-5, 2.17e-5]   # [GPD] ixx, iyy, izz [kg m^2] (products of inertia 0)
# Motor order M1..M4 as in the firmware and its logs (motor.m1 .. motor.m4): front-right,
# rear-right, rear-left, front-left. Positions: [GPD] prop links at (+-0.028, +-0.028) m
# (the urdf's arm = 0.0397 m is 0.028 * sqrt(2)). Spins: [FW] raising M2 and M4 yaws the body
# positively (+z up), so M2, M4 spin clockwise and M1, M3 counter-clockwise seen from above;
# [RPY]'s rotor_directions agree.
rotors:
  - {position: [0.028, -0.028, 0.0], spin: ccw}   # M1 front-right
  - {position: [-0.028, -0.028, 0.0], spin: cw}   # M2 rear-right
  - {position: [-0.028, 0.028, 0.0], spin: ccw}   # M3 rear-left
  - {position: [0.028, 0.028, 0.0], spin: cw}     # M4 front-left
# [GPD] kf = 3.16e-10 N/rpm^2; 1 rpm = 2 pi / 60 rad/s, so k_f = 3.16e-10 * (60 / (2 pi))^2.
thrust_coefficient: 2.8815745e-8     # [N/(rad/s)^2]
# [GPD] km = 7.94e-12 N m/rpm^2, converted likewise (moment constant k_m / k_f = 0.0251 m).
drag_torque_coefficient: 7.2404118e-10   # [N m/(rad/s)^2]
rotor_speed_min: 0.0                 # [rad/s] ([GPD] models no idle speed)
# [GPD] MAX_RPM = sqrt(thrust2weight * m * g / (4 kf)) with thrust2weight = 2.25, g = 9.8:
# 21702.6 rpm = 2272.7 rad/s. Hover then needs 1515.9 rad/s (67 % of the maximum).
rotor_speed_max: 2272.7              # [rad/s]
motor_time_constant_up: 0.072        # [RPY] tau_m [s] (one value for both directions)
motor_time_constant_down: 0.072      # [RPY] tau_m [s]
# [GPD] rotor drag force = -drag_coeff * (sum of the four rotor speeds [rad/s]) * v_B with
# drag_coeff_xy = 9.1785e-7, drag_coeff_z = 10.311e-7 [kg/rad]. Linearised at hover
# (4 * 1515.9 rad/s) and divided by the mass: D = diag(0.2061, 0.2061, 0.2316) [1/s].
rotor_drag: [0.2061, 0.2061, 0.2316]
