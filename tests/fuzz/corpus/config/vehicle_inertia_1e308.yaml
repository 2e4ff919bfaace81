vehicle: {preset: iris, inertia: [1e308, 1e308, 1e308]}
