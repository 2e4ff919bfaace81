"""flemc: quadrotor planning, simulation, tuning and identification.

Minimum-snap planning through waypoints (min_snap, plan), the flat map from flat outputs to
attitude, rates, thrust and torques (FlatMap), closed-loop simulation of the FL-EMC and SE(3)
controllers (simulate), gain tuning (tune), identification from a flight log (identify) and
flight-log reading (read_log), all from one YAML config (load_config, load_config_string).

SI units everywhere (m, s, rad, kg, N, N m); world frame z up, gravity -9.81 m/s^2 along z;
attitude angles are the XYZ Euler angles R_WB = Rx(roll) Ry(pitch) Rz(yaw). Arrays are numpy
float64. See docs/python.md.
"""

try:
    import numpy as _numpy  # noqa: F401  (the module's arrays are numpy arrays)
except ImportError as _error:
    import sys as _sys

    raise ImportError(
        f"flemc needs numpy, which {_sys.executable} does not have: flemc is built for Debian's "
        "/usr/bin/python3 with python3-numpy (scripts/dev setup installs it)") from _error

from ._flemc import (
    ConfigError,
    Config,
    FlatMap,
    LogError,
    Trajectory,
    Vehicle,
    default_config,
    domain_status_names,
    identify,
    load_config,
    load_config_string,
    min_snap,
    plan,
    read_log,
    simulate,
    tune,
)

__all__ = [
    "ConfigError",
    "Config",
    "FlatMap",
    "LogError",
    "Trajectory",
    "Vehicle",
    "default_config",
    "domain_status_names",
    "identify",
    "load_config",
    "load_config_string",
    "min_snap",
    "plan",
    "read_log",
    "simulate",
    "tune",
]
