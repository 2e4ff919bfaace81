# h_r, h_psi left to a random-drift disturbance estimate.
fl_emc: {cancel_known_terms: false, disturbance_order: 2}
