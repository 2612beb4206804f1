#!/usr/bin/env python3
"""The columns of the rolling-damping table in docs/effects.md from a study's folder: per case, the
initial porosity, tau/sigma_n at 0.5, 1.0, 1.5 and 2.0 mm of shear and the rise at 2 mm, each as
mean ± sd over the packing seeds (read from DIR/study.csv and each case's curves.csv).

    bench/rolling_damping/at_displacements.py DIR
"""
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from curves_csv import interpolate, read_rows  # noqa: E402 (bench/curves_csv.py)
from study_csv import read_complete_cases  # noqa: E402 (bench/study_csv.py)

AT_MM = [0.5, 1.0, 1.5, 2.0]


def case_row(folder):
    ratio, rise = [], []
    try:
        rows = read_rows(f"{folder}/curves.csv")
    except (OSError, ValueError) as e:
        sys.exit(f"at_displacements.py: {e}")
    for r in rows:
        if r["stage"] != "shear":
            continue
        u = float(r["shear_displacement_mm"])
        ratio.append((u, float(r["shear_stress_kPa"]) / float(r["normal_stress_kPa"])))
        rise.append((u, float(r["vertical_displacement_mm"])))
    values = [interpolate(ratio, x) for x in AT_MM] + [interpolate(rise, AT_MM[-1])]
    if any(v is None for v in values):
        sys.exit(f"at_displacements.py: {folder} was not sheared to {AT_MM[-1]} mm")
    return values


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    try:
        rows = read_complete_cases(folder)
    except (OSError, ValueError) as e:
        sys.exit(f"at_displacements.py: {e}")
    cases = {}
    for r in rows:
        values = [float(r["initial_porosity"])] + case_row(f"{folder}/cases/{r['name']}")
        cases.setdefault(r["case"], []).append(values)
    print("| case | runs | n0 | " + " | ".join(f"τ/σn at {x} mm" for x in AT_MM) + f" | rise at {AT_MM[-1]} mm (mm) |")
    print("|---|---|" + "---|" * (2 + len(AT_MM)))
    for name, runs in cases.items():
        cells = []
        for column in zip(*runs):
            sd = statistics.stdev(column) if len(column) > 1 else float("nan")
            cells.append(f"{statistics.mean(column):.3f} ± {sd:.3f}")
        print(f"| {name} | {len(runs)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
