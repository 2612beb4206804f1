#!/usr/bin/env python3
"""Side by side: the curve features of a study's cases at several time-step factors, grouped by
normal stress, with the mean and the scatter between packings, and each factor's difference from
the smallest one in standard errors of a difference of means. Reads the study's own index (DIR/study.csv, written by `shearbox study`).
Any column of study.csv may be the key: a numeric one sorts its values (the smallest is the
reference), another (`--key case`) keeps them in the study's order (the first is the reference).

    bench/time_step/compare.py DIR [--key solver.safety_factor]
"""
import argparse
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from study_csv import read_complete_cases  # noqa: E402 (bench/study_csv.py)

FEATURES = [
    ("initial_porosity", "n0", "{:.3f}"),
    ("peak_stress_ratio", "peak τ/σn", "{:.3f}"),
    ("peak_displacement_mm", "at (mm)", "{:.2f}"),
    ("residual_stress_ratio", "residual τ/σn", "{:.3f}"),
    ("max_contraction_mm", "contraction (mm)", "{:.3f}"),
    ("final_vertical_displacement_mm", "final dilation (mm)", "{:.2f}"),
    ("max_dilation_rate", "max dv/du", "{:.3f}"),
    ("wall_seconds", "wall (s)", "{:.0f}"),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study_dir")
    parser.add_argument("--key", default="solver.safety_factor")
    args = parser.parse_args()
    try:
        rows = read_complete_cases(args.study_dir)
    except (OSError, ValueError) as e:
        sys.exit(f"compare.py: {e}")
    if args.key not in rows[0]:
        sys.exit(f"compare.py: {args.study_dir}/study.csv has no column '{args.key}'")

    def stress_of(r):
        # A stress set for the whole study is not a column: the servo's mean stands for it.
        if "test.normal_stress" in r:
            return float(r["test.normal_stress"])
        return round(float(r["mean_normal_stress_kPa"])) * 1e3

    stresses = sorted({stress_of(r) for r in rows})

    def level_of(r):
        try:
            return float(r[args.key])
        except ValueError:
            return r[args.key]

    keyed = [level_of(r) for r in rows]
    numeric = all(isinstance(v, float) for v in keyed)
    levels = sorted(set(keyed)) if numeric else list(dict.fromkeys(keyed))
    if len(levels) < 2:
        sys.exit(f"compare.py: needs two values of {args.key} or more, found {levels}")
    reference = levels[0]

    def name(level):
        return f"{level:g}" if numeric else level

    header = " | ".join(f"{name(level)}: seeds; mean ± sd" for level in levels)
    versus = " | ".join(f"{name(level)} − {name(reference)}" for level in levels[1:])
    print(f"| σn (kPa) | feature ({args.key}) | {header} | {versus} |")
    print("|---|---|" + "---|" * (2 * len(levels) - 1))
    for stress in stresses:
        for column, label, fmt in FEATURES:
            groups = [[float(r[column]) for r in rows
                       if stress_of(r) == stress and level_of(r) == level]
                      for level in levels]
            cells = []
            for values in groups:
                sd = statistics.stdev(values) if len(values) > 1 else float("nan")
                cells.append(" / ".join(fmt.format(v) for v in values) +
                             f"; {fmt.format(statistics.mean(values))} ± {fmt.format(sd)}")
            differences = []
            for values in groups[1:]:
                base = groups[0]
                if column == "wall_seconds":
                    differences.append(f"× {statistics.mean(base) / statistics.mean(values):.2f} faster")
                    continue
                # The standard error of a difference of two means of n packings each.
                pooled = math.sqrt((statistics.variance(base) + statistics.variance(values)) / 2)
                se = pooled * math.sqrt(1 / len(base) + 1 / len(values))
                diff = statistics.mean(values) - statistics.mean(base)
                differences.append(f"{diff:+.3f} ({diff / se:+.1f} se)" if se > 0 else f"{diff:+.3f}")
            print(f"| {stress / 1e3:g} | {label} | " + " | ".join(cells + differences) + " |")

if __name__ == "__main__":
    main()
