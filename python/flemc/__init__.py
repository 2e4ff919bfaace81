"""flemc: quadrotor planning, simulation, tuning and identification.

Minimum-snap planning through waypoints (min_snap, plan), the flat map from flat outputs to
attitude, rates, thrust and torques (FlatMap), closed-loop simulation of the FL-EMC and SE(3)
controllers (simulate), gain tuning (tune), identification from a flight log (identify) and
flight-log reading (read_log), all from one YAML config (load_config, load_config_string).

SI units everywhere (m, s, rad, kg, N, N m); world frame z up, gravity -9.81 m/s^2 along z;
attitude angles are the XYZ Euler angles R_WB = Rx(roll) Ry(pitch) Rz(yaw). Arrays are numpy
float64. See docs/python.md.
"""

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
