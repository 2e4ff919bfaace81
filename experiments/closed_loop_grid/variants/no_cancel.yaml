# h_r, h_psi left to the disturbance estimate instead of cancelled from measurements.
fl_emc: {cancel_known_terms: false}
