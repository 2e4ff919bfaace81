#!/usr/bin/env python3
"""RMS position error of two metrics.csv files (same scenarios, `<condition>-<seed>` names):
per condition the mean and the worst over its seeds, and the identified design's ratio to the
default's. Standard library only."""
import csv
import sys
from collections import OrderedDict


def read(path):
    rows = OrderedDict()
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["controller"] != "fl_emc":
                continue
            diverged = row["diverged"] == "true"
            rows[row["scenario"]] = (float(row["rms_position_error_m"]), diverged)
    return rows


def by_condition(rows):
    groups = OrderedDict()
    for scenario, value in rows.items():
        groups.setdefault(scenario.rsplit("-", 1)[0], []).append(value)
    return groups


def main(default_csv, identified_csv):
    default = by_condition(read(default_csv))
    identified = by_condition(read(identified_csv))
    print(f"{'condition':<12}{'seeds':>6}{'default mean':>14}{'ident. mean':>13}{'ratio':>7}"
          f"{'default worst':>15}{'ident. worst':>14}{'ratio':>7}  diverged (d/i)")
    for condition, d in default.items():
        i = identified[condition]
        d_rms = [v for v, _ in d]
        i_rms = [v for v, _ in i]
        d_mean, i_mean = sum(d_rms) / len(d_rms), sum(i_rms) / len(i_rms)
        d_worst, i_worst = max(d_rms), max(i_rms)
        print(f"{condition:<12}{len(d):>6}{1e3 * d_mean:>14.2f}{1e3 * i_mean:>13.2f}"
              f"{i_mean / d_mean:>7.3f}{1e3 * d_worst:>15.2f}{1e3 * i_worst:>14.2f}"
              f"{i_worst / d_worst:>7.3f}  {sum(x for _, x in d)}/{sum(x for _, x in i)}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: summarize.py DEFAULT_METRICS_CSV IDENTIFIED_METRICS_CSV")
    main(sys.argv[1], sys.argv[2])
