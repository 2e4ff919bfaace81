# AscTec Hummingbird as modelled in RotorS (ethz-asl/rotors_simulator,
# rotors_description/urdf/hummingbird.xacro; its header credits Wang et al., "Novel Dynamic
# Inversion Architecture Design for Quadrocopter Control").
name: hummingbird
mass: 0.68                           # [kg] xacro property mass
inertia: [0.007, 0.007, 0.012]       # [kg m^2] body_inertia ixx, iyy, izz
# RotorS places the rotors on the body axes at arm_length 0.17 m: front and back spin cw, left
# and right ccw. The plus layout has the same spins per position, in PX4's + motor order
# (right, left, front, rear) rather than RotorS's (front, left, back, right). RotorS's
# rotor_offset_top (0.01 m above the CoM) does not change thrust torques and is left out.
layout: plus
arm_length: 0.17                     # [m]
thrust_coefficient: 8.54858e-6       # [N/(rad/s)^2] motor_constant
moment_constant: 0.016               # [m] moment_constant = k_m / k_f
rotor_speed_min: 0.0                 # [rad/s] (RotorS has no lower limit)
rotor_speed_max: 838.0               # [rad/s] max_rot_velocity; hover needs 441.7 rad/s (53 %)
motor_time_constant_up: 0.0125       # [s] time_constant_up
motor_time_constant_down: 0.025      # [s] time_constant_down
# RotorS's motor model applies per rotor the force -|Omega_i| * rotor_drag_coefficient * v_perp
# (v_perp: body velocity perpendicular to the rotor axis) with rotor_drag_coefficient =
# 8.06428e-5 [N/((rad/s)(m/s))]. Linearised at hover (4 rotors at 441.7 rad/s) and divided by the
# mass: D_xy = 4 * 441.7 * 8.06428e-5 / 0.68 = 0.2095 [1/s]; nothing along the rotor axis.
rotor_drag: [0.2095, 0.2095, 0.0]
