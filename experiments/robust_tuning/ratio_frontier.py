#!/usr/bin/env python3
"""Per candidate of a tune's history: its cost ratios to the initial design (the first row) on the
training draws the initial design held (cost below tune.cost.divergence, default 100), and for
each bound on the largest ratio the candidate with the lowest mean ratio within it.

    experiments/robust_tuning/ratio_frontier.py OUT/<preset>/history_<controller>.csv [DIVERGENCE]

It shows what a strict max of ratios leaves on the table: a candidate slightly worse on one draw
and much better on the rest.
"""
import csv
import sys

BOUNDS = (1.0, 1.02, 1.05, 1.1, 1.2)


def main() -> int:
    if len(sys.argv) not in (2, 3):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    divergence = float(sys.argv[2]) if len(sys.argv) == 3 else 100.0
    try:
        with open(sys.argv[1], newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"ratio_frontier: {e}", file=sys.stderr)
        return 2
    draws = [k for k in (rows[0] if rows else {}) if k.startswith("cost_")]
    if not draws:
        print(f"ratio_frontier: {sys.argv[1]}: no cost_* columns", file=sys.stderr)
        return 2
    initial = rows[0]
    held = [k for k in draws if float(initial[k]) < divergence]
    print(f"{len(rows)} evaluations; the initial design held {len(held)} of {len(draws)} draws")
    scored = []
    for r in rows:
        ratios = [float(r[k]) / float(initial[k]) for k in held]
        scored.append((max(ratios), sum(ratios) / len(ratios), r["evaluation"]))
    for bound in BOUNDS:
        within = [s for s in scored if s[0] <= bound]
        largest, mean, evaluation = min(within, key=lambda s: s[1])
        print(f"largest ratio <= {bound}: evaluation {evaluation}, mean ratio {mean:.3f}, "
              f"largest {largest:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
