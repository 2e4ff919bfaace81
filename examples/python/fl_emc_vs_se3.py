#!/usr/bin/env python3
"""Plan the demo trajectory, fly it with FL-EMC and SE(3) in every scenario of the config, and
plot the position error of both controllers over time.

    PYTHONPATH=build/python python3 examples/python/fl_emc_vs_se3.py [CONFIG] [-o DIR]

Writes DIR/position_error.png (default DIR: out/python-example) and prints the RMS errors.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flemc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def position_error_m(log):
    """|p - p_ref| per logged control step [m]."""
    return np.sqrt(sum((log[axis] - log[axis + "_ref"]) ** 2 for axis in ("px", "py", "pz")))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=ROOT / "data" / "configs" / "demo.yaml")
    parser.add_argument("-o", "--out", default="out/python-example", type=pathlib.Path)
    args = parser.parse_args()

    config = flemc.load_config(args.config)
    trajectory = flemc.plan(config)
    print(f"planned {trajectory.segments} segments, {trajectory.duration:.2f} s, "
          f"feasible: {trajectory.summary['feasible']}")
    logs = flemc.simulate(config, trajectory=trajectory)

    figure, axes = plt.subplots(len(logs), 1, sharex=True, figsize=(8, 3 * len(logs)),
                                squeeze=False)
    for ax, (scenario, controllers) in zip(axes[:, 0], logs.items()):
        for controller, log in controllers.items():
            rms_mm = 1e3 * log["metrics"]["rms_position_error_m"]
            print(f"{scenario:16s} {controller:8s} rms position error {rms_mm:7.2f} mm")
            ax.plot(log["t"], 1e3 * position_error_m(log), label=f"{controller} ({rms_mm:.1f} mm rms)")
        ax.set_title(scenario)
        ax.set_ylabel("|p - p_ref| [mm]")
        ax.legend()
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    figure.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out / "position_error.png", dpi=100)
    print(f"wrote {args.out / 'position_error.png'}")


if __name__ == "__main__":
    main()
