#!/usr/bin/env python3
"""Table of identify's errors against the simulated truth, designed manoeuvre vs figure-eight.

    compare.py VEHICLE_PRESET EIGHT_IDENTIFICATION_YAML EXCITE_IDENTIFICATION_YAML

The truth is the preset with the mismatch of simulate-eight.yaml / simulate-excite.yaml (both
the same): k_f x 1.05, inertia x 1.15, rotor drag x 1.3, motor lag x 1.2, wind [1, 0.5, 0], no
accelerometer bias. Prints one markdown row per parameter: truth, then for each log the
estimate, |error| and reported sigma, and which log has the smaller error and sigma.
"""
import sys

import yaml

THRUST_SCALE, INERTIA_SCALE, DRAG_SCALE, LAG_SCALE = 1.05, 1.15, 1.3, 1.2
WIND = [1.0, 0.5, 0.0]


def truth(preset):
    v = yaml.safe_load(open(preset))
    t = {"k_f/m": v["thrust_coefficient"] * THRUST_SCALE / v["mass"]}
    for i, a in enumerate("xyz"):
        t[f"drag_{a}"] = v["rotor_drag"][i] * DRAG_SCALE
        t[f"wind_{a}"] = WIND[i]
        t[f"bias_{a}"] = 0.0
    for i, a in enumerate(["xx", "yy", "zz"]):
        t[f"J_{a}"] = v["inertia"][i] * INERTIA_SCALE
    t["tau_up"] = v["motor_time_constant_up"] * LAG_SCALE
    t["tau_down"] = v["motor_time_constant_down"] * LAG_SCALE
    return t


def estimates(path):
    d = yaml.safe_load(open(path))
    veh = d["result"]["vehicle"]
    tr = d["translational"]
    p = tr["parameters"]
    # identify marks the thrust term not identifiable (std_dev null) when the log cannot separate it.
    kf_sigma = None if p["thrust_c2_mps2"]["std_dev"] is None else veh["thrust_coefficient"]["std_dev"] / tr["mass_kg"]
    out = {"k_f/m": (tr["thrust_coefficient_per_mass"], kf_sigma, True)}
    for a in "xyz":
        q = p[f"drag_{a}_per_s"]
        accepted = veh.get(f"rotor_drag_{a}", {}).get("accepted", True)
        out[f"drag_{a}"] = (q["value"], q["std_dev"], accepted)
        out[f"wind_{a}"] = (p[f"wind_{a}_mps"]["value"], p[f"wind_{a}_mps"]["std_dev"], True)
        out[f"bias_{a}"] = (p[f"accel_bias_{a}_mps2"]["value"], p[f"accel_bias_{a}_mps2"]["std_dev"], True)
    for a in ["xx", "yy", "zz"]:
        q = veh[f"inertia_{a}"]
        out[f"J_{a}"] = (q["value"], q["std_dev"], q["accepted"])
    for a in ["up", "down"]:
        q = veh[f"motor_time_constant_{a}"]
        out[f"tau_{a}"] = (q["value"], q["std_dev"], q["accepted"])
    return out


def cell(est, t):
    """A sigma of None (identify: not identifiable) counts as infinitely large."""
    value, sigma, accepted = est
    err = abs(value - t)
    rel = f" ({100 * err / abs(t):.3g} %)" if t != 0 else ""
    note = "" if accepted else " (not used)"
    shown = "not identifiable" if sigma is None else f"{sigma:.2g}"
    return err, float("inf") if sigma is None else sigma, f"{value:.6g}{note} | {err:.2g}{rel} | {shown}"


def main():
    preset, eight, excite = sys.argv[1:4]
    t = truth(preset)
    e8, ex = estimates(eight), estimates(excite)
    print("| parameter | truth | eight 60 s: estimate | error | sigma | excite 30 s: estimate | error | sigma | smaller error / sigma |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, value in t.items():
        err8, sig8, c8 = cell(e8[name], value)
        errx, sigx, cx = cell(ex[name], value)
        better = ("excite" if errx < err8 else "eight") + " / " + ("excite" if sigx < sig8 else "eight")
        print(f"| {name} | {value:.6g} | {c8} | {cx} | {better} |")


if __name__ == "__main__":
    main()
