#!/usr/bin/python3
"""The grains of one test for shear.in: bench/liggghts/gen_data.py's random loose packing (no
overlaps), with three atom types declared and a simulation box around the whole shear box.

Usage: grains.py SEED OUT [gen_data.py options, e.g. --dmin 3.6e-3 --dmax 6.45e-3]
"""
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
seed, out, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
generator = os.path.join(here, "..", "..", "liggghts", "gen_data.py")
subprocess.run([sys.executable, generator, "--seed", seed, "--out", out, "--csv", os.devnull] + rest, check=True)
with open(out) as f:
    lines = f.read().split("\n")
bounds = {"xlo": "-0.02 0.08 xlo xhi", "ylo": "-0.001 0.061 ylo yhi", "zlo": "-0.001 0.08 zlo zhi"}
for i, line in enumerate(lines):
    if line.endswith("atom types"):
        lines[i] = "3 atom types"
    for key, text in bounds.items():
        if line.endswith(key + " " + key[0] + "hi"):
            lines[i] = text
with open(out, "w") as f:
    f.write("\n".join(lines))
