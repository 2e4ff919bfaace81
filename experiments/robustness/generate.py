#!/usr/bin/env python3
"""Writes the robustness grid's configs to OUT_DIR: plan_<preset>.yaml (the planned reference)
and <preset>_<reference>.yaml (the simulate configs, one per preset and reference).

Every config holds the whole uncertainty grid as scenarios, each run with FL-EMC, SE(3) and INDI at
their default gains: truth mass and inertia x0.70 .. x1.30, rotor lag x0.5 / x1 / x2, mean wind
0 / 5 / 10 m/s with turbulence, and a latency the controller is not told about (0 or 10 ms on the
position and attitude samples, as from a motion-capture link). JSON is valid YAML, so the
configs are written with the standard library only.

With --held-out it writes a second grid whose every axis value, seed, figure-eight and planned path
differ from the first (mass and inertia x0.78 .. x1.22, lag x0.75 / x1.5, wind 3 / 8 m/s, latency
5 / 15 ms): the check that a default chosen while looking at the first grid holds beside it.

With --metrics-start S every scenario's metrics count from S seconds on (`metrics_start`): the
error once the start transient (the wind, the mass error and the latency all present at t = 0)
has passed; the divergence check still covers the whole run.

    generate.py [--held-out] [--metrics-start S] OUT_DIR PLAN_TRAJECTORY_DIR
PLAN_TRAJECTORY_DIR/<preset>/trajectory.yaml: where run.sh writes `flemc plan OUT_DIR/plan_<preset>.yaml`.
"""
import json
import os
import sys

PRESETS = ["crazyflie", "hummingbird", "iris"]
MASS_INERTIA_SCALES = [0.70, 0.85, 1.00, 1.15, 1.30]
LAG_SCALES = [0.5, 1.0, 2.0]
WIND_SPEEDS_M_S = [0.0, 5.0, 10.0]
UNSTATED_LATENCIES_S = [0.0, 0.010]
# Turbulence intensity per mean wind speed [m/s] (x, y, z), length scale 10 m.
TURBULENCE_FRACTION = [0.1, 0.1, 0.05]
TURBULENCE_LENGTH_SCALE_M = 10.0
# Realistic sensor noise (position 2 mm, attitude 2 mrad, gyro 5 mrad/s, accelerometer 0.05 m/s^2).
NOISE = {"position": 0.002, "attitude": 0.002, "gyro": 0.005, "accelerometer": 0.05}
HOVER = {"position": [0.0, 0.0, 1.5], "yaw": 0.0, "duration": 15.0}
# 4.4 m/s peak speed, about 40 deg peak tilt.
FIGURE_EIGHT = {"center": [0.0, 0.0, 1.5], "amplitude": [2.5, 1.2, 0.0], "period": 5.0,
                "duration": 15.0}
REFERENCES = ["plan", "figure_eight", "hover"]
# The held-out grid: no value shared with the one above.
HELD_OUT = {
    "mass_inertia_scales": [0.78, 0.92, 1.08, 1.22],
    "lag_scales": [0.75, 1.5],
    "wind_speeds_m_s": [3.0, 8.0],
    "unstated_latencies_s": [0.005, 0.015],
    "first_seed": 1001,
    "hover": {"position": [1.0, -0.5, 2.0], "yaw": 0.7, "duration": 15.0},
    # 4.0 m/s peak speed, faster turns in y (period 4 s).
    "figure_eight": {"center": [0.5, 0.0, 2.0], "amplitude": [2.0, 0.9, 0.0], "period": 4.0,
                     "duration": 15.0},
    "waypoints": [[0.0, 0.0, 1.5], [3.0, -1.0, 2.0], [5.0, 1.0, 1.5], [2.0, 3.0, 2.5],
                  [-1.0, 2.0, 1.5], [0.0, 0.0, 1.5]],
    "yaw": {"mode": "waypoints", "values": [0.0, -0.5, 0.5, 1.5, 2.5, 3.0]},
}
# The planned reference: the demo's waypoints and limits (data/configs/demo.yaml), per preset.
PLAN = {
    "waypoints": [[0.0, 0.0, 1.0], [2.0, 1.0, 1.5], [4.0, 0.0, 1.2], [4.0, 3.0, 2.0],
                  [2.0, 2.0, 1.0], [0.0, 3.0, 1.5], [-1.0, 1.5, 1.2], [0.0, 0.0, 1.0]],
    "yaw": {"mode": "waypoints", "values": [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]},
    "time_allocation": {"method": "ipopt", "objective": "time"},
    "limits": {"max_velocity": 3.0, "max_acceleration": 5.0, "max_tilt": 0.5,
               "max_body_rate_xy": 4.0, "max_body_rate_z": 1.5},
    "sample_rate_hz": 100,
}


def scenario_name(mass, lag, wind, latency):
    return "m%03d_lag%03d_wind%02d_lat%02d" % (round(mass * 100), round(lag * 100), round(wind),
                                               round(latency * 1000))


def axes(held_out):
    if held_out:
        return (HELD_OUT["mass_inertia_scales"], HELD_OUT["lag_scales"],
                HELD_OUT["wind_speeds_m_s"], HELD_OUT["unstated_latencies_s"],
                HELD_OUT["first_seed"] - 1)
    return MASS_INERTIA_SCALES, LAG_SCALES, WIND_SPEEDS_M_S, UNSTATED_LATENCIES_S, 0


def scenarios(held_out, metrics_start_s=0.0):
    masses, lags, winds, latencies, seed = axes(held_out)
    for mass in masses:
        for lag in lags:
            for wind in winds:
                for latency in latencies:
                    seed += 1
                    sensors = {key: {"noise": sigma} for key, sigma in NOISE.items()}
                    sensors["position"]["latency"] = latency
                    sensors["attitude"]["latency"] = latency
                    entry = {
                        "name": scenario_name(mass, lag, wind, latency),
                        "mismatch": {"mass_scale": mass, "inertia_scale": mass,
                                     "motor_time_constant_scale": lag},
                        "sensors": sensors,
                        "seed": seed,
                    }
                    if metrics_start_s > 0.0:
                        entry["metrics_start"] = metrics_start_s
                    if wind > 0.0:
                        entry["wind"] = {
                            "mean": [wind, 0.0, 0.0],
                            "turbulence": {
                                "intensity": [wind * f for f in TURBULENCE_FRACTION],
                                "length_scale": TURBULENCE_LENGTH_SCALE_M,
                            },
                        }
                    yield entry


def plan(held_out):
    if not held_out:
        return PLAN
    return dict(PLAN, waypoints=HELD_OUT["waypoints"], yaw=HELD_OUT["yaw"])


def config(preset, reference, plan_dir, held_out, metrics_start_s):
    simulation = {"controllers": ["fl_emc", "se3", "indi"], "write_logs": False,
                  "scenarios": list(scenarios(held_out, metrics_start_s))}
    if reference == "hover":
        simulation["hover"] = HELD_OUT["hover"] if held_out else HOVER
    elif reference == "figure_eight":
        simulation["figure_eight"] = HELD_OUT["figure_eight"] if held_out else FIGURE_EIGHT
    else:
        simulation["trajectory"] = os.path.abspath(
            os.path.join(plan_dir, preset, "trajectory.yaml"))
    return {"vehicle": preset, "simulation": simulation}


def write(path, document):
    """Whole file or nothing: a temporary file renamed into place."""
    with open(path + ".tmp", "w") as f:
        json.dump(document, f, indent=1)
        f.write("\n")
    os.replace(path + ".tmp", path)


def usage(message):
    """A usage error: the message and the synopsis on stderr, exit 2."""
    print("generate.py: " + message + "\n" + __doc__, file=sys.stderr)
    sys.exit(2)


def main():
    args = sys.argv[1:]
    held_out = bool(args) and args[0] == "--held-out"
    if held_out:
        args = args[1:]
    metrics_start_s = 0.0
    if args and args[0] == "--metrics-start":
        try:
            metrics_start_s = float(args[1])
        except (IndexError, ValueError):
            usage("--metrics-start needs a number of seconds")
        shortest_s = min(HOVER["duration"], FIGURE_EIGHT["duration"], HELD_OUT["hover"]["duration"],
                         HELD_OUT["figure_eight"]["duration"])
        if not 0.0 <= metrics_start_s < shortest_s:
            usage("--metrics-start must be in [0, %g) s (the runs last %g s), got %s"
                  % (shortest_s, shortest_s, args[1]))
        args = args[2:]
    if len(args) != 2:
        usage("expected OUT_DIR and PLAN_TRAJECTORY_DIR")
    out_dir, plan_dir = args
    os.makedirs(out_dir, exist_ok=True)
    for preset in PRESETS:
        write(os.path.join(out_dir, "plan_%s.yaml" % preset), {"vehicle": preset, "plan": plan(held_out)})
        for reference in REFERENCES:
            write(os.path.join(out_dir, "%s_%s.yaml" % (preset, reference)),
                  config(preset, reference, plan_dir, held_out, metrics_start_s))


if __name__ == "__main__":
    main()
