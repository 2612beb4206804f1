#!/usr/bin/env python3
"""The rows of docs/validation_runs.md from one run's curves.csv, by that file's definitions:
porosity and coordination number at the start of shear; peak = largest tau/sigma_n;
residual = mean tau over mean sigma_n between 7.2 and 8 mm (or the last tenth of a shorter run);
contraction = lowest cap position below its height at the start of shear; dilation = the highest
above it; final = the cap at the last point; tau and the cap at a list of displacements; the mean
sigma_n over the shear and its largest excursion; the steps of each stage the file holds (the
wall time is in `shearbox info RUN/results.h5`).

    bench/validation_summary.py RUN/curves.csv [--at 0.1,0.3,0.5,1,2,4,6,8]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from curves_csv import interpolate, read_rows  # noqa: E402 (bench/curves_csv.py)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("curves")
    parser.add_argument("--at", default="0.1,0.3,0.5,0.74,1,2,3,4,5,6,7,8")
    args = parser.parse_args()
    try:
        rows = read_rows(args.curves)
    except (OSError, ValueError) as e:
        sys.exit(f"validation_summary.py: {e}")
    shear = [r for r in rows if r["stage"] == "shear"]
    if len(shear) < 2:
        sys.exit(f"validation_summary.py: {args.curves} has fewer than two shear points")

    def col(r, name):
        return float(r[name])

    u = [col(r, "shear_displacement_mm") for r in shear]
    tau = [col(r, "shear_stress_kPa") for r in shear]
    sigma = [col(r, "normal_stress_kPa") for r in shear]
    cap = [col(r, "vertical_displacement_mm") for r in shear]
    first = shear[0]
    v0 = cap[0]
    rise = [c - v0 for c in cap]

    print(f"shear points       {len(shear)}, {u[0]:.3f} to {u[-1]:.3f} mm")
    print(f"at start of shear  porosity {col(first, 'porosity'):.4f}, "
          f"coordination {col(first, 'coordination_number'):.2f}")
    ratio = [t / s for t, s in zip(tau, sigma)]
    k = max(range(len(ratio)), key=ratio.__getitem__)
    print(f"peak               tau/sigma_n {ratio[k]:.3f} ({tau[k]:.1f} kPa) at {u[k]:.2f} mm")
    lo, hi = (7.2, 8.0) if u[-1] >= 8.0 - 1e-9 else (u[-1] * 0.9, u[-1])
    window = [i for i in range(len(u)) if lo <= u[i] <= hi]
    if window:
        t_mean = sum(tau[i] for i in window) / len(window)
        s_mean = sum(sigma[i] for i in window) / len(window)
        print(f"residual           {lo:.2f}-{hi:.2f} mm: tau {t_mean:.1f} kPa, tau/sigma_n {t_mean / s_mean:.3f}")
    s_mean = sum(sigma) / len(sigma)
    s_dev = max(abs(s - s_mean) for s in sigma)
    print(f"sigma_n            mean {s_mean:.2f} kPa, largest excursion {s_dev:.2f} kPa "
          f"(min {min(sigma):.2f}, max {max(sigma):.2f})")
    j = min(range(len(rise)), key=rise.__getitem__)
    contraction = -rise[j] if rise[j] < 0 else 0.0
    print(f"contraction        {contraction:.4f} mm" + (f" at {u[j]:.2f} mm" if contraction > 0 else " (none)"))
    j = max(range(len(rise)), key=rise.__getitem__)
    print(f"dilation           {rise[j]:+.3f} mm at {u[j]:.2f} mm; final {rise[-1]:+.3f} mm at {u[-1]:.2f} mm")
    tau_at, rise_at = [], []
    tau_points, rise_points = list(zip(u, tau)), list(zip(u, rise))
    for x in (float(a) for a in args.at.split(",")):
        t = interpolate(tau_points, x)
        c = interpolate(rise_points, x)
        if t is not None:
            tau_at.append(f"{x:g}: {t:.1f}")
            rise_at.append(f"{x:g}: {c:+.3f}")
    print("tau at mm (kPa)    " + " / ".join(tau_at))
    print("cap rise at mm     " + " / ".join(rise_at))
    stages = []  # [name, its first row, its last row], in order
    for r in rows:
        if not stages or stages[-1][0] != r["stage"]:
            stages.append([r["stage"], r, r])
        stages[-1][2] = r
    for name, first_row, last_row in stages:
        begin, end = int(float(first_row["step"])), int(float(last_row["step"]))
        print(f"stage {name:<13}steps {begin} to {end} ({end - begin} steps), "
              f"simulated time {col(first_row, 'time_s'):.4f} to {col(last_row, 'time_s'):.4f} s")


if __name__ == "__main__":
    main()
