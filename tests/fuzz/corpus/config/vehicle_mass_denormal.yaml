vehicle: {preset: iris, mass: 5e-324}
