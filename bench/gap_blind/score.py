#!/usr/bin/env python3
"""Scores blind gap diagnoses against the answer key: which effect was ranked first, whether the
held-out gap was at least halved by the re-run. A set made on several lab packings
(make_sets.sh LAB_SEEDS) is scored once per packing (folders setNN and setNN_sK).
Usage: score.py ANSWERS.csv DIAGNOSES_DIR"""
import csv
import json
import os
import re
import sys

answers, diagnoses = sys.argv[1], sys.argv[2]
folders = sorted(os.listdir(diagnoses)) if os.path.isdir(diagnoses) else []
rows = []
for a in csv.DictReader(open(answers)):
    found = [f for f in folders if re.fullmatch(re.escape(a["set"]) + r"(_s\d+)?", f)] or [a["set"]]
    for f in found:
        path = os.path.join(diagnoses, f, "gap.json")
        row = dict(a, set=f)
        rows.append((row, json.load(open(path)) if os.path.exists(path) else None))

def same(truth, name):
    # "none" (no gap beyond the scatter) names no effect either: right where nothing but mu and
    # mu_r moved, which may lie within a packing's scatter.
    if truth == "recalibration" and name == "none":
        return True
    return sorted(truth.split("+")) == sorted(name.split("+"))

print("| set | truth | ranked first | rank of the truth | fitted | held-out gap before | after | halved |")
print("|---|---|---|---|---|---|---|---|")
right = halved = scored = 0
confusion = {}
for a, g in rows:
    if g is None:
        print(f"| {a['set']} | {a['truth']} | (no diagnosis) | | | | | |")
        continue
    scored += 1
    first = g["verdict"] if g["verdict"] != "none" else "none"
    names = [e["name"] for e in g["effects"]]
    rank = next((i + 1 for i, n in enumerate(names) if same(a["truth"], n)), None)
    fitted = ", ".join(f"{k.split('.')[-1]}={v:.3g}" for k, v in g["effects"][0]["parameters"].items())
    before, after = g.get("gap_before", float("nan")), g.get("gap_after", float("nan"))
    ok = same(a["truth"], first)
    half = after <= 0.5 * before
    right += ok
    halved += half
    confusion.setdefault(a["truth"], {}).setdefault(first, 0)
    confusion[a["truth"]][first] += 1
    print(f"| {a['set']} | {a['truth']} ({a['parameters']}) | {first} | {rank} | {fitted} | {before:.2f} | {after:.2f} | {'yes' if half else 'no'} |")
print()
print(f"True effect ranked first: {right} of {scored}; held-out gap at least halved: {halved} of {scored}.")
print()
columns = sorted({c for r in confusion.values() for c in r})
print("| truth \\ ranked first | " + " | ".join(columns) + " |")
print("|---|" + "---|" * len(columns))
for t in sorted(confusion):
    print(f"| {t} | " + " | ".join(str(confusion[t].get(c, "")) for c in columns) + " |")
