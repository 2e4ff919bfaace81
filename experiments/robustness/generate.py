#!/usr/bin/env python3
"""Writes the robustness grid's configs to OUT_DIR: plan_<preset>.yaml (the planned reference)
and <preset>_<reference>.yaml (the simulate configs, one per preset and reference).

Every config holds the whole uncertainty grid as scenarios, each run with FL-EMC, SE(3) and INDI at
their default gains: truth mass and inertia x0.70 .. x1.30, rotor lag x0.5 / x1 / x2, mean wind
0 / 5 / 10 m/s with turbulence, and a latency the controller is not told about (0 or 10 ms on the
position and attitude samples, as from a motion-capture link). JSON is valid YAML, so the
configs are written with the standard library only.

    generate.py OUT_DIR PLAN_TRAJECTORY_DIR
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


def scenarios():
    seed = 0
    for mass in MASS_INERTIA_SCALES:
        for lag in LAG_SCALES:
            for wind in WIND_SPEEDS_M_S:
                for latency in UNSTATED_LATENCIES_S:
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
                    if wind > 0.0:
                        entry["wind"] = {
                            "mean": [wind, 0.0, 0.0],
                            "turbulence": {
                                "intensity": [wind * f for f in TURBULENCE_FRACTION],
                                "length_scale": TURBULENCE_LENGTH_SCALE_M,
                            },
                        }
                    yield entry


def config(preset, reference, plan_dir):
    simulation = {"controllers": ["fl_emc", "se3", "indi"], "write_logs": False,
                  "scenarios": list(scenarios())}
    if reference == "hover":
        simulation["hover"] = HOVER
    elif reference == "figure_eight":
        simulation["figure_eight"] = FIGURE_EIGHT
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


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out_dir, plan_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    for preset in PRESETS:
        write(os.path.join(out_dir, "plan_%s.yaml" % preset), {"vehicle": preset, "plan": PLAN})
        for reference in REFERENCES:
            write(os.path.join(out_dir, "%s_%s.yaml" % (preset, reference)),
                  config(preset, reference, plan_dir))


if __name__ == "__main__":
    main()
