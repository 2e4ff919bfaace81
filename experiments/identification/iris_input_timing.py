#!/usr/bin/env python3
"""How much of the Gazebo iris log's angular acceleration its PWM columns can explain.

    python3 experiments/identification/iris_input_timing.py [--shift ROWS OUT.csv]

Prints, for roll and pitch: the spacing of the PWM breakpoints (the 10 Hz samples the CSV
interpolates to 100 Hz), the R^2 of a straight-line fit of the logged angular acceleration on
the PWM differential at those samples for a range of delays, and the share of the angular
acceleration's variance its 100 ms means hold (what inputs sampled at 10 Hz could carry at
best). With --shift it also writes a copy of the log with the PWM columns delayed by ROWS
rows, for `flemc identify data/configs/identify-iris.yaml --log OUT.csv`.
Plain Python (no numpy): the log has 5564 rows.
"""
import csv
import os
import sys
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))
LOG = os.path.join(HERE, "..", "..", "data", "logs", "gazebo-iris-quadrotor_model.csv")
# Rows per 100 ms (the log is at 100 Hz): the window of one 10 Hz PWM sample.
ROWS_PER_SAMPLE = 10
# Delays scanned between a PWM sample and the angular acceleration [rows].
MAX_DELAY_ROWS = 10


def fit(x, y):
    """Slope and R^2 of the least-squares line y = a + b x."""
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    return sxy / sxx, sxy * sxy / (sxx * syy)


def main():
    with open(LOG, newline="") as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    u = [[float(r["u%d" % i]) for i in range(4)] for r in rows]
    dw = [[float(r["ang_acc_b_%s" % a]) for a in "xyz"] for r in rows]
    # Breakpoints: rows where the slope of any PWM column changes.
    breaks = [0] + [k for k in range(1, n - 1)
                    if any(abs((u[k + 1][i] - u[k][i]) - (u[k][i] - u[k - 1][i])) > 1e-6 for i in range(4))]
    spacing = Counter(b - a for a, b in zip(breaks, breaks[1:]))
    print("rows %d, PWM breakpoints %d, spacing [rows: count] %s" % (n, len(breaks), spacing.most_common(4)))
    # PX4 quad-X motor order (FRD): u0 front-right, u1 rear-left, u2 front-left, u3 rear-right.
    differential = {
        "roll": [(a[1] + a[2]) - (a[0] + a[3]) for a in u],
        "pitch": [(a[0] + a[2]) - (a[1] + a[3]) for a in u],
    }
    for axis, name in ((0, "roll"), (1, "pitch")):
        x = differential[name]
        y = [d[axis] for d in dw]
        scan = []
        for delay in range(0, MAX_DELAY_ROWS + 1):
            xs = [x[k] for k in breaks if k + delay < n]
            ys = [y[k + delay] for k in breaks if k + delay < n]
            scan.append((delay, fit(xs, ys)[1]))
        best = max(scan, key=lambda s: s[1])
        print("%-5s R^2 of angular acceleration on the PWM differential at its samples, by delay [rows]: %s"
              % (name, " ".join("%d:%.2f" % s for s in scan)))
        print("%-5s best delay %d rows (%d ms): R^2 %.2f" % (name, best[0], 10 * best[0], best[1]))
    for axis in range(3):
        y = [d[axis] for d in dw]
        half = ROWS_PER_SAMPLE // 2
        means = [sum(y[max(0, k - half):min(n, k + half)]) / len(y[max(0, k - half):min(n, k + half)])
                 for k in range(n)]
        m, mm = sum(y) / n, sum(means) / n
        share = sum((a - mm) ** 2 for a in means) / sum((a - m) ** 2 for a in y)
        print("axis %s: share of the angular acceleration's variance in its 100 ms means %.2f" % ("xyz"[axis], share))
    if len(sys.argv) == 4 and sys.argv[1] == "--shift":
        shift, out = int(sys.argv[2]), sys.argv[3]
        with open(LOG, newline="") as f:
            table = list(csv.reader(f))
        header, body = table[0], table[1:]
        columns = [header.index("u%d" % i) for i in range(4)]
        shifted = []
        for k, row in enumerate(body):
            row = list(row)
            source = body[min(max(k - shift, 0), n - 1)]
            for c in columns:
                row[c] = source[c]
            shifted.append(row)
        with open(out, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(header)
            writer.writerows(shifted)
        print("wrote %s (PWM delayed by %d rows)" % (out, shift))


if __name__ == "__main__":
    main()
