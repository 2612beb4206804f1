#!/usr/bin/env python3
"""Side by side: the curve features of a study's cases at several time-step factors, grouped by
normal stress, with the mean and the scatter between packings, and each factor's difference from
the smallest one in standard errors of a difference of means. Reads the study's own index (DIR/study.csv, written by `shearbox study`).

    bench/time_step/compare.py DIR [--key solver.safety_factor]
"""
import argparse
import csv
import math
import statistics
import sys

FEATURES = [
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
        with open(f"{args.study_dir}/study.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f)]
    except OSError as e:
        sys.exit(f"compare.py: {e}")
    if not rows or args.key not in rows[0]:
        sys.exit(f"compare.py: {args.study_dir}/study.csv has no column '{args.key}'")
    incomplete = [r["name"] for r in rows if r["status"] != "complete"]
    if incomplete:
        sys.exit("compare.py: cases not complete: " + ", ".join(incomplete))

    stresses = sorted({float(r["test.normal_stress"]) for r in rows})
    levels = sorted({float(r[args.key]) for r in rows})
    if len(levels) < 2:
        sys.exit(f"compare.py: needs two values of {args.key} or more, found {levels}")
    reference = levels[0]
    header = " | ".join(f"{level:g}: seeds; mean ± sd" for level in levels)
    versus = " | ".join(f"{level:g} − {reference:g}" for level in levels[1:])
    print(f"| σn (kPa) | feature ({args.key}) | {header} | {versus} |")
    print("|---|---|" + "---|" * (2 * len(levels) - 1))
    for stress in stresses:
        for column, label, fmt in FEATURES:
            groups = [[float(r[column]) for r in rows
                       if float(r["test.normal_stress"]) == stress and float(r[args.key]) == level]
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
