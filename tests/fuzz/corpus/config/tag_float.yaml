vehicle: {preset: iris, mass: !!float 1.6}
