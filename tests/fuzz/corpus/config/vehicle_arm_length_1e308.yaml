vehicle: {preset: hummingbird, arm_length: 1e308}
