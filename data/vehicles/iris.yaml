# 3DR Iris as modelled in PX4 SITL (PX4/PX4-SITL_gazebo-classic, models/iris/iris.sdf.jinja).
name: iris
mass: 1.5                            # [kg] base_link mass (the sdf's rotor and IMU links add 0.035 kg)
inertia: [0.029125, 0.029125, 0.055225]  # [kg m^2] base_link ixx, iyy, izz
# Not a symmetric X: the front rotors sit at y = +-0.22 m, the rear ones at +-0.20 m. Rotor
# joint poses of the sdf (x forward, y left, z up) in its (and PX4's) motor order, with each
# motor plugin's turningDirection.
rotors:
  - {position: [0.13, -0.22, 0.023], spin: ccw}   # rotor_0 front-right
  - {position: [-0.13, 0.20, 0.023], spin: ccw}   # rotor_1 back-left
  - {position: [0.13, 0.22, 0.023], spin: cw}     # rotor_2 front-left
  - {position: [-0.13, -0.20, 0.023], spin: cw}   # rotor_3 back-right
thrust_coefficient: 5.84e-6          # [N/(rad/s)^2] motorConstant
moment_constant: 0.06                # [m] momentConstant = k_m / k_f
rotor_speed_min: 0.0                 # [rad/s] (the motor model has no lower limit)
rotor_speed_max: 1100.0              # [rad/s] maxRotVelocity; hover needs 793.7 rad/s (72 %)
motor_time_constant_up: 0.0125       # [s] timeConstantUp
motor_time_constant_down: 0.025      # [s] timeConstantDown
# The motor plugin applies per rotor -|Omega_i| * rotorDragCoefficient * v_perp with
# rotorDragCoefficient = 1.75e-4. Linearised at hover (4 rotors at 793.7 rad/s) and divided by
# the mass: D_xy = 4 * 793.7 * 1.75e-4 / 1.5 = 0.3704 [1/s]; nothing along the rotor axis.
rotor_drag: [0.3704, 0.3704, 0.0]
