# The defaults (FlEmcOptions): disturbance order 1, known terms cancelled, position +
# acceleration, yaw angle + rate.
{}
