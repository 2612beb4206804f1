#!/usr/bin/python3
"""How conservative the engine's rotational time-step criterion is for clumps.

The engine (core/integrate/time_step.cpp) bounds a grain's step by sqrt(m/k) for translation and
sqrt(I_min / (2 (k_s r^2 + k_n d^2))) for rotation, d the member's offset from the centre. The
exact limit of a free rigid body on one linear spring of stiffness k along u, acting at the lever
l from its centre, is 1/omega with omega^2 = k (1/m + (l x u)^T I^-1 (l x u)) (translation and
rotation coupled). This script sets the criterion's largest omega^2 against the exact one over
every contact point on every member, normal and tangential springs, for spheres and the clumps
shearbox builds (a row of equal members whose outer surfaces are `aspect` diameters apart).
A margin above 1 is conservative; a lone sphere's is the reference every other shape is held to.

Usage: bench/time_step/clump_rotation_margin.py [--kn-over-ks 1.0]
"""
import argparse

import numpy as np


def clump(members, aspect, rng, samples=400_000):
    """Mass (density 1), principal moments and member offsets of a row of unit spheres."""
    if members == 1:
        m = 4.0 / 3.0 * np.pi
        return m, np.full(3, 0.4 * m), np.zeros((1, 3))
    span = 2.0 * aspect - 2.0
    offsets = np.column_stack([np.linspace(-span / 2, span / 2, members), np.zeros(members), np.zeros(members)])
    lo = np.array([-span / 2 - 1, -1, -1])
    p = lo + (-2 * lo) * rng.random((samples, 3))
    inside = np.zeros(samples, bool)
    for o in offsets:
        inside |= ((p - o) ** 2).sum(1) < 1.0
    mass = np.prod(-2 * lo) * inside.mean()
    q = p[inside]
    q -= q.mean(0)  # the row is symmetric, so its axes are principal
    moments = mass * np.array([(q[:, 1] ** 2 + q[:, 2] ** 2).mean(), (q[:, 0] ** 2 + q[:, 2] ** 2).mean(),
                               (q[:, 0] ** 2 + q[:, 1] ** 2).mean()])
    return mass, moments, offsets


def exact_omega2(mass, moments, offsets, kn, ks, rng, directions=3000):
    inv_i = 1.0 / moments
    s = rng.normal(size=(directions, 3))
    s /= np.linalg.norm(s, axis=1)[:, None]
    best = 0.0
    for o in offsets:
        for n in s:
            lever = o + n  # the contact point on the unit member
            a = np.cross(lever, n)
            best = max(best, kn * (1.0 / mass + (a * a * inv_i).sum()))
            t1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
            t1 /= np.linalg.norm(t1)
            t2 = np.cross(n, t1)
            arms = np.array([np.cross(lever, t1), np.cross(lever, t2)])
            coupled = arms @ np.diag(inv_i) @ arms.T + np.eye(2) / mass
            best = max(best, ks * np.linalg.eigvalsh(coupled).max())
    return best


def criterion_omega2(mass, moments, offsets, kn, ks):
    d2 = max((o * o).sum() for o in offsets)
    return max(max(kn, ks) / mass, 2.0 * (ks + kn * d2) / moments.min())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kn-over-ks", type=float, default=1.0)
    args = ap.parse_args()
    kn, ks = args.kn_over_ks, 1.0
    rng = np.random.default_rng(1)
    print(f"k_n/k_s = {kn:g}; margin = criterion omega^2 / exact omega^2 (step margin = its square root)")
    print("| members | aspect ratio | I/(m r^2), smallest / largest | margin | step margin |")
    print("|---|---|---|---|---|")
    for members, aspect in [(1, 1.0), (2, 1.1), (2, 1.3), (2, 1.5), (2, 2.0), (3, 1.5), (3, 2.0), (4, 3.0)]:
        mass, moments, offsets = clump(members, aspect, rng)
        margin = criterion_omega2(mass, moments, offsets, kn, ks) / exact_omega2(mass, moments, offsets, kn, ks, rng)
        print(f"| {members} | {aspect:.1f} | {moments.min() / mass:.3f} / {moments.max() / mass:.3f} | "
              f"{margin:.2f} | {np.sqrt(margin):.2f} |")


if __name__ == "__main__":
    main()
