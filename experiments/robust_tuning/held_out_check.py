#!/usr/bin/env python3
"""A larger held-out check of one tuned controller: flies campaign.yaml's distribution (the
robust-tuning one) on PRESET with the defaults and with OUT_DIR/PRESET/gains.yaml, RUNS draws each
(seed SEED, apart from the tuner's draws), and prints how often the tuned design diverges where the
defaults held, the tuned / default RMS ratio over the draws both held, and the drawn parameters of
each new divergence.

    experiments/robust_tuning/held_out_check.py OUT_DIR PRESET CONTROLLER [RUNS] [SEED]

RUNS defaults to 1024 and SEED to 11. Uses $FLEMC, else build/apps/flemc. Writes
OUT_DIR/check_PRESET_CONTROLLER/ (the two campaigns' folders and configs).
"""
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHOWN = ("mass_scale", "inertia_scale", "thrust_coefficient_scale", "rotor_lag_scale",
         "unstated_latency_s", "wind_speed_m_s", "initial_position_error_m")


def campaign_config(preset, controller, runs, seed, gains):
    with open(os.path.join(HERE, "campaign.yaml")) as f:
        text = f.read()
    edits = [(r"^vehicle: hummingbird$", f"vehicle: {preset}" + (f"\ncontroller: {gains}" if gains else "")),
             (r"^  controllers: \[fl_emc, se3, indi\]$", f"  controllers: [{controller}]"),
             (r"^  runs: \d+$", f"  runs: {runs}"),
             (r"^  seed: \d+$", f"  seed: {seed}")]
    for pattern, line in edits:
        text, n = re.subn(pattern, line, text, count=1, flags=re.M)
        if n != 1:
            raise SystemExit(f"held_out_check: campaign.yaml has no line matching {pattern}")
    return text


def fly(flemc, folder, name, text):
    path = os.path.join(folder, name + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(folder, name)
    # The campaign's progress lines go to stderr: shown only when it fails.
    done = subprocess.run([flemc, "campaign", path, "-o", out], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        raise SystemExit(f"held_out_check: flemc campaign {path} exited {done.returncode}")
    with open(os.path.join(out, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) not in (4, 5, 6):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir, preset, controller = sys.argv[1:4]
    runs = int(sys.argv[4]) if len(sys.argv) > 4 else 1024
    seed = int(sys.argv[5]) if len(sys.argv) > 5 else 11
    gains = os.path.abspath(os.path.join(out_dir, preset, "gains.yaml"))
    if not os.path.isfile(gains):
        print(f"held_out_check: {gains}: no such file (run run.sh first)", file=sys.stderr)
        return 2
    flemc = os.environ.get("FLEMC", os.path.join(ROOT, "build", "apps", "flemc"))
    folder = os.path.join(out_dir, f"check_{preset}_{controller}")
    os.makedirs(folder, exist_ok=True)
    default = fly(flemc, folder, "default", campaign_config(preset, controller, runs, seed, None))
    tuned = fly(flemc, folder, "tuned", campaign_config(preset, controller, runs, seed, gains))
    diverged = f"{controller}_diverged"
    rms = f"{controller}_rms_position_m"
    new = [(d, t) for d, t in zip(default, tuned) if t[diverged] == "1" and d[diverged] == "0"]
    held = [(d, t) for d, t in zip(default, tuned) if t[diverged] == "0" and d[diverged] == "0"]
    ratios = [float(t[rms]) / float(d[rms]) for d, t in held]
    print(f"{preset} {controller}, {runs} draws (seed {seed}): diverged default "
          f"{sum(d[diverged] == '1' for d in default)}, tuned {sum(t[diverged] == '1' for t in tuned)}, "
          f"tuned where the defaults held {len(new)}")
    if ratios:
        print(f"  tuned / default RMS over the {len(ratios)} draws both held: mean "
              f"{sum(ratios) / len(ratios):.3f}, largest {max(ratios):.3g}, "
              f"above 1.2x: {sum(r > 1.2 for r in ratios)}")
    for d, t in new:
        drawn = ", ".join(f"{k} {float(d[k]):.3g}" for k in SHOWN)
        print(f"  run {d['run']}: diverged at {float(t[controller + '_diverged_at_s']):.2f} s, "
              f"saturated {100 * float(t[controller + '_saturation']):.0f} %; {drawn}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
