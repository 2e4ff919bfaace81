# Disturbance order 2 (random drift): the predictor also estimates the disturbance's rate.
fl_emc: {disturbance_order: 2}
