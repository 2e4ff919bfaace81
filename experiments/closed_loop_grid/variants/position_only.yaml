# The position channels corrected by the position sensor only.
fl_emc: {position_measurements: position}
