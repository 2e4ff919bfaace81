vehicle: {preset: iris, inertia: [1e-300, 1e-300, 1e-300]}
