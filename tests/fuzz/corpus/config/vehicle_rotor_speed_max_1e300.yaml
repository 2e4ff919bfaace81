vehicle: {preset: iris, rotor_speed_max: 1e300}
