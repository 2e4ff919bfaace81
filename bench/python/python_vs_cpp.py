#!/usr/bin/env python3
"""The Python module's overhead against the C++ it wraps, on the two targets of docs/python.md:

  min_snap    flemc.min_snap at N segments vs BM_MinSnap3D_Banded/N of flemc_bench_planner
              (the same kind of problem: a random 3-D chain, steps ~1-3 m, durations 0.8-2 s)
  simulate    load_config + simulate of a config in this process vs the `flemc simulate`
              command (the CLI also writes its logs; both plan the reference first)

    PYTHONPATH=build/python taskset -c 1 /usr/bin/python3 bench/python/python_vs_cpp.py [--build build]

Times are the median of --repeat runs; run pinned, on an idle machine, and quote the load.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import flemc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def random_chain(segments, seed=42):
    rng = np.random.default_rng(seed)
    steps = rng.uniform(-2.0, 2.0, (segments, 3)) * [1.0, 1.0, 0.5]
    waypoints = np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    return waypoints, rng.uniform(0.8, 2.0, segments)


def median_time(function, repeat, number):
    """Median over `repeat` batches of the wall time of one call [s]."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            function()
        times.append((time.perf_counter() - start) / number)
    return statistics.median(times)


def cpp_min_snap_us_per_segment(build, segments, repeat):
    program = build / "bench" / "flemc_bench_planner"
    out = subprocess.run(
        [program, f"--benchmark_filter=BM_MinSnap3D_Banded/{segments}$",
         f"--benchmark_repetitions={repeat}", "--benchmark_format=json"],
        capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return statistics.median(b["real_time"] for b in runs) * {"ns": 1e-3, "us": 1.0}[
        runs[0]["time_unit"]] / segments


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=ROOT / "build", type=pathlib.Path)
    parser.add_argument("--segments", default=1000, type=int)
    parser.add_argument("--config", default=ROOT / "data" / "configs" / "demo.yaml")
    parser.add_argument("--repeat", default=5, type=int)
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")

    waypoints, durations = random_chain(args.segments)
    python_s = median_time(lambda: flemc.min_snap(waypoints, durations), args.repeat, 200)
    python_us = 1e6 * python_s / args.segments
    cpp_us = cpp_min_snap_us_per_segment(args.build, args.segments, args.repeat)
    print(f"min_snap N={args.segments}: python {python_us:.3f} us/segment, "
          f"C++ {cpp_us:.3f} us/segment, ratio {python_us / cpp_us:.2f} (target <= 1.5)")

    with tempfile.TemporaryDirectory() as out:
        command = [args.build / "apps" / "flemc", "simulate", args.config, "-o", out]
        cli_s = median_time(lambda: subprocess.run(command, check=True, capture_output=True),
                            args.repeat, 1)
    python_s = median_time(lambda: flemc.simulate(flemc.load_config(args.config)), args.repeat, 1)
    print(f"simulate {pathlib.Path(args.config).name}: python {1e3 * python_s:.0f} ms, "
          f"CLI {1e3 * cli_s:.0f} ms, ratio {python_s / cli_s:.2f} (target <= 1.2)")


if __name__ == "__main__":
    main()
