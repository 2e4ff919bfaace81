#!/usr/bin/env python3
"""Summarises the robustness grid run by run.sh: one row per cell (preset, reference, scenario)
with both controllers' RMS position error and divergence, the share of cells each controller
holds, the FL-EMC / SE(3) ratio distribution, and per preset a heat map (gnuplot, PNG).

    summarize.py [--held-out] OUT_DIR   (reads OUT_DIR/<preset>_<reference>/metrics.csv)
Writes OUT_DIR/cells.csv, OUT_DIR/summary.md and OUT_DIR/heatmap_<preset>.png (with gnuplot).
"""
import csv
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate  # noqa: E402  (the grid's axes)

# A cell counts as "held" when the run did not diverge (flemc simulate's divergence check).
RATIO_TARGET = 0.5  # the ratio FL-EMC should reach in most cells where both hold


def read_metrics_yaml(path):
    """metrics.yaml as flemc simulate writes it (scenario, controller, key: value), for runs of
    a flemc without metrics.csv (comparisons with an earlier build)."""
    runs, scenario, controller = {}, None, None
    with open(path) as f:
        for line in f:
            indent = len(line) - len(line.lstrip(" "))
            text = line.strip()
            if not text or text.startswith("#") or text == "scenarios:":
                continue
            key, _, value = text.partition(":")
            key = key.strip('"')
            if indent == 2:
                scenario = key
            elif indent == 4:
                controller = key
                runs[(scenario, controller)] = {}
            else:
                runs[(scenario, controller)][key] = value.strip().strip('"')
    return runs


def read_metrics(path):
    if not os.path.exists(path):
        return read_metrics_yaml(os.path.join(os.path.dirname(path), "metrics.yaml"))
    runs = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            runs[(row["scenario"], row["controller"])] = row
    return runs


CONTROLLER_LABELS = {"fl_emc": "FL-EMC", "se3": "SE(3)", "indi": "INDI"}


def cells(out_dir, held_out):
    for preset in generate.PRESETS:
        for reference in generate.REFERENCES:
            path = os.path.join(out_dir, "%s_%s" % (preset, reference), "metrics.csv")
            runs = read_metrics(path)
            flown = sorted({controller for (_, controller) in runs},
                           key=list(CONTROLLER_LABELS).index)
            for s in generate.scenarios(held_out):
                name = s["name"]
                cell = {
                    "preset": preset, "reference": reference, "scenario": name,
                    "mass_inertia_scale": s["mismatch"]["mass_scale"],
                    "lag_scale": s["mismatch"]["motor_time_constant_scale"],
                    "wind_m_s": s.get("wind", {}).get("mean", [0.0])[0],
                    "unstated_latency_s": s["sensors"]["position"]["latency"],
                }
                for controller in flown:
                    run = runs[(name, controller)]
                    cell[controller + "_rms_m"] = float(run["rms_position_error_m"])
                    cell[controller + "_diverged"] = run["diverged"] == "true"
                    cell[controller + "_saturation"] = float(run["saturation_fraction"])
                yield cell


def ratio(cell, a="fl_emc", b="se3"):
    """a's RMS over b's where both hold, else None."""
    if cell[a + "_diverged"] or cell[b + "_diverged"]:
        return None
    return cell[a + "_rms_m"] / cell[b + "_rms_m"] if cell[b + "_rms_m"] > 0 else None


def percentile(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    k = (len(values) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return values[lo] + (values[hi] - values[lo]) * (k - lo)


def stats(group, a, b):
    n = len(group)
    ratios = [r for r in (ratio(c, a, b) for c in group) if r is not None]
    return {
        "cells": n,
        "a_holds": sum(not c[a + "_diverged"] for c in group),
        "b_holds": sum(not c[b + "_diverged"] for c in group),
        "only_a_diverges": sum(c[a + "_diverged"] and not c[b + "_diverged"] for c in group),
        "only_b_diverges": sum(c[b + "_diverged"] and not c[a + "_diverged"] for c in group),
        "both_hold": len(ratios),
        "ratio_le_target": sum(r <= RATIO_TARGET for r in ratios),
        "ratio_le_1": sum(r <= 1.0 for r in ratios),
        "ratio_median": percentile(ratios, 0.5), "ratio_p90": percentile(ratios, 0.9),
        "ratio_max": max(ratios) if ratios else float("nan"),
    }


def pct(k, n):
    return "%d/%d (%.0f %%)" % (k, n, 100.0 * k / n) if n else "0/0"


def summary_rows(all_cells, a="fl_emc", b="se3", per_reference=True):
    groups = [("all", all_cells)]
    for preset in generate.PRESETS:
        groups.append((preset, [c for c in all_cells if c["preset"] == preset]))
        if not per_reference:
            continue
        for reference in generate.REFERENCES:
            groups.append(("%s %s" % (preset, reference),
                           [c for c in all_cells
                            if c["preset"] == preset and c["reference"] == reference]))
    la, lb = CONTROLLER_LABELS[a], CONTROLLER_LABELS[b]
    lines = ["| cells | n | %s holds | %s holds | only %s diverges | only %s diverges | "
             "ratio <= %.1f | ratio <= 1 | median ratio | p90 ratio | max ratio |"
             % (la, lb, la, lb, RATIO_TARGET),
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, group in groups:
        s = stats(group, a, b)
        lines.append("| %s | %d | %s | %s | %d | %d | %s | %s | %.3g | %.3g | %.3g |" % (
            label, s["cells"], pct(s["a_holds"], s["cells"]), pct(s["b_holds"], s["cells"]),
            s["only_a_diverges"], s["only_b_diverges"],
            pct(s["ratio_le_target"], s["both_hold"]), pct(s["ratio_le_1"], s["both_hold"]),
            s["ratio_median"], s["ratio_p90"], s["ratio_max"]))
    return lines


def worst_cells(all_cells, count=20):
    """The cells that break the targets: FL-EMC diverging alone, then the largest ratios above
    the target; at most `count` rows."""
    alone = [c for c in all_cells if c["fl_emc_diverged"] and not c["se3_diverged"]]
    rated = sorted((c for c in all_cells if ratio(c) is not None), key=ratio, reverse=True)
    lines = ["| preset | reference | scenario | FL-EMC RMS [mm] | SE(3) RMS [mm] | ratio | "
             "FL-EMC saturated |", "|---|---|---|---|---|---|---|"]
    for c in (alone + [c for c in rated if ratio(c) > RATIO_TARGET])[:count]:
        r = ratio(c)
        lines.append("| %s | %s | %s | %s | %.1f | %s | %.0f %% |" % (
            c["preset"], c["reference"], c["scenario"],
            "diverged" if c["fl_emc_diverged"] else "%.1f" % (1e3 * c["fl_emc_rms_m"]),
            1e3 * c["se3_rms_m"], "-" if r is None else "%.2f" % r,
            100.0 * c["fl_emc_saturation"]))
    return lines


# Heat-map codes beyond the log2 ratio: which controller diverged.
CODE_FL_DIVERGED = 4.0
CODE_SE3_DIVERGED = -4.0
CODE_BOTH_DIVERGED = 5.0
LOG2_CLIP = 3.0  # ratios beyond 8x / below 1/8 share the end colour


def heatmap(out_dir, preset, preset_cells, held_out):
    """Rows: mass/inertia x lag; columns: reference x wind x latency. Colour: log2 ratio."""
    data_path = os.path.join(out_dir, "heatmap_%s.dat" % preset)
    masses, lags, winds, latencies, _ = generate.axes(held_out)
    rows = [(m, l) for m in masses for l in lags]
    cols = [(r, w, t) for r in generate.REFERENCES for w in winds for t in latencies]
    index = {(c["mass_inertia_scale"], c["lag_scale"], c["reference"], c["wind_m_s"],
              c["unstated_latency_s"]): c for c in preset_cells}
    with open(data_path + ".tmp", "w") as f:
        for i, (m, l) in enumerate(rows):
            for j, (r, w, t) in enumerate(cols):
                c = index[(m, l, r, w, t)]
                if c["fl_emc_diverged"] and c["se3_diverged"]:
                    v = CODE_BOTH_DIVERGED
                elif c["fl_emc_diverged"]:
                    v = CODE_FL_DIVERGED
                elif c["se3_diverged"]:
                    v = CODE_SE3_DIVERGED
                else:
                    v = max(-LOG2_CLIP, min(LOG2_CLIP, math.log2(max(ratio(c), 1e-9))))
                f.write("%d %d %.4f\n" % (j, i, v))
            f.write("\n")
    os.replace(data_path + ".tmp", data_path)
    if not shutil.which("gnuplot"):
        return
    ytics = ", ".join('"m%.2f lag%.1f" %d' % (m, l, i) for i, (m, l) in enumerate(rows))
    xtics = ", ".join('"%s w%d l%d" %d' % (r[:4], w, round(t * 1e3), j)
                      for j, (r, w, t) in enumerate(cols))
    png = os.path.join(out_dir, "heatmap_%s.png" % preset)
    script = f"""
set terminal pngcairo size 1400,800 font ",9"
set output "{png}.tmp"
set title "{preset}: log2(FL-EMC RMS / SE(3) RMS); +4 (dark red): FL-EMC alone diverged, -4 (dark blue): SE(3) alone diverged, +5 (black): both"
set xtics ({xtics}) rotate by 60 right
set ytics ({ytics})
set xrange [-0.5:{len(cols) - 0.5}]
set yrange [-0.5:{len(rows) - 0.5}]
set cbrange [-5:5]
set palette defined (-5 "#08306b", -3.01 "#08306b", -3 "#2166ac", 0 "#f7f7f7", 3 "#b2182b", 3.01 "#67000d", 4.5 "#67000d", 4.51 "black", 5 "black")
set view map
unset key
plot "{data_path}" using 1:2:3 with image
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    os.replace(png + ".tmp", png)


def main():
    args = sys.argv[1:]
    held_out = bool(args) and args[0] == "--held-out"
    if held_out:
        args = args[1:]
    if len(args) != 1:
        sys.exit(__doc__)
    out_dir = args[0]
    all_cells = list(cells(out_dir, held_out))
    keys = list(all_cells[0].keys())
    with open(os.path.join(out_dir, "cells.csv.tmp"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys + ["ratio_fl_emc_se3"])
        writer.writeheader()
        for c in all_cells:
            r = ratio(c)
            writer.writerow({**c, "ratio_fl_emc_se3": "" if r is None else "%.6g" % r})
    os.replace(os.path.join(out_dir, "cells.csv.tmp"), os.path.join(out_dir, "cells.csv"))
    lines = ["## FL-EMC vs SE(3) (ratio = FL-EMC RMS / SE(3) RMS where both hold)", ""]
    lines += summary_rows(all_cells)
    if "indi_diverged" in all_cells[0]:
        lines += ["", "## INDI vs SE(3)", ""]
        lines += summary_rows(all_cells, "indi", "se3", per_reference=False)
        lines += ["", "## FL-EMC vs INDI", ""]
        lines += summary_rows(all_cells, "fl_emc", "indi", per_reference=False)
    lines += ["", "## Cells that break the targets (FL-EMC diverging alone first)", ""]
    lines += worst_cells(all_cells)
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out_dir, "summary.md.tmp"), "w") as f:
        f.write(text)
    os.replace(os.path.join(out_dir, "summary.md.tmp"), os.path.join(out_dir, "summary.md"))
    for preset in generate.PRESETS:
        heatmap(out_dir, preset, [c for c in all_cells if c["preset"] == preset], held_out)
    print(text)


if __name__ == "__main__":
    main()
