# flemc demo: the configuration `flemc demo` runs by default.
# `flemc config --defaults` lists every key with its default; `flemc config --check FILE`
# validates a file and prints the resolved vehicle.

# The AscTec Hummingbird preset (data/vehicles/hummingbird.yaml). A preset can be overridden:
#   vehicle: {preset: hummingbird, mass: 0.75}
vehicle: hummingbird
