#!/usr/bin/env python3
"""How far one packing departs from the model's mean, and whether its stresses share the departure.

Reads the baseline runs of a gap signature (CACHE/KEY/cases/baseline/normal_stress=S_seed=K/curves.csv)
and, optionally, the runs of one more packing (a folder of normal_stress=S... case folders, such as a
null lab made by make_sets.sh). Prints, per feature, each seed's departure from the mean of the
baseline seeds at every normal stress in units of the pooled sample sd.

  bench/gap_blind/packing_departure.py CACHE/KEY [RUNS_GLOB_PREFIX]
  e.g. bench/gap_blind/packing_departure.py OUT/cache/32afe67514066c9c 'OUT/runs/cases/blind/set91_'
"""
import csv
import glob
import re
import statistics as st
import sys


def features(path):
    rows = [r for r in csv.DictReader(open(path)) if r["stage"] == "shear"]
    u = [float(r["shear_displacement_mm"]) for r in rows]
    ratio = [float(r["shear_stress_kPa"]) / float(r["normal_stress_kPa"]) for r in rows]
    cap = [float(r["vertical_displacement_mm"]) for r in rows]

    def mean_over(a, b):
        return st.mean(t for x, t in zip(u, ratio) if a <= x <= b)

    return {"peak": max(ratio), "tau/sn 0.5-1.5 mm": mean_over(0.5, 1.5),
            "tau/sn 3-5 mm": mean_over(3.0, 5.0), "final cap": cap[-1]}


def main():
    base = sys.argv[1] + "/cases/baseline"
    runs = {}
    for path in glob.glob(base + "/normal_stress=*_seed=*/curves.csv"):
        m = re.search(r"normal_stress=(\d+)_seed=(\d+)", path)
        runs[(int(m.group(1)), int(m.group(2)))] = features(path)
    stresses = sorted({s for s, _ in runs})
    seeds = sorted({k for _, k in runs})
    extra = {}
    if len(sys.argv) > 2:
        for s in stresses:
            found = glob.glob(f"{sys.argv[2]}normal_stress={s}*/curves.csv")
            if found:
                extra[s] = features(found[0])
    print("stresses (kPa):", " / ".join(str(s // 1000) for s in stresses))
    for name in runs[(stresses[0], seeds[0])]:
        mean = {s: st.mean(runs[(s, k)][name] for k in seeds) for s in stresses}
        sd = st.mean(st.stdev(runs[(s, k)][name] for k in seeds) for s in stresses)
        line = [f"{name:<18} sd {sd:.3f}"]
        for k in seeds:
            line.append(f"seed {k} " + " / ".join(f"{(runs[(s, k)][name] - mean[s]) / sd:+.1f}" for s in stresses))
        if len(extra) == len(stresses):
            line.append("other " + " / ".join(f"{(extra[s][name] - mean[s]) / sd:+.1f}" for s in stresses))
        print(" | ".join(line))


if __name__ == "__main__":
    main()
