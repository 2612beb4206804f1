#!/usr/bin/env bash
# Measures the signature of a physical effect (docs/effects.md): the x3 calibration test at 40, 80
# and 160 kPa, three packing seeds, without the effect and at each magnitude given, and a table of
# the curve features (mean and spread over the seeds) per stress and magnitude.
#
#   scripts/effect_signature.sh OUT_DIR NAME "--set k=v ..." [NAME "--set k=v ..." ...]
#
# e.g. scripts/effect_signature.sh sig/cohesion \
#        gamma5 "--set contact.cohesion=capillary --set material.surface_tension=5" \
#        gamma20 "--set contact.cohesion=capillary --set material.surface_tension=20"
#
# Environment: SHEARBOX (the binary, default build/app/shearbox), JOBS (runs at once, default 2),
# SHEAR (shear displacement in m, default 0.005), SEEDS (default "1 2 3"), STRESSES (kPa,
# default "40 80 160"). A finished run (its summary.json exists) is not run again; one cut off
# continues from its checkpoint, so the script can be stopped and started again.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=$1
shift
[ $(( $# % 2 )) -eq 0 ] || { echo "usage: $0 OUT_DIR NAME \"SETS\" [NAME \"SETS\" ...]" >&2; exit 2; }
shearbox=${SHEARBOX:-$here/build/app/shearbox}
jobs=${JOBS:-2}
shear=${SHEAR:-0.005}
seeds=${SEEDS:-1 2 3}
stresses=${STRESSES:-40 80 160}
mkdir -p "$out"

cases=("none" "")
while [ $# -gt 0 ]; do cases+=("$1" "$2"); shift 2; done

list=$out/cases.txt
: > "$list"
for ((c = 0; c < ${#cases[@]}; c += 2)); do
  for s in $stresses; do
    for seed in $seeds; do
      printf '%s\t%s\t%s\t%s\n' "${cases[c]}" "$s" "$seed" "${cases[c + 1]}" >> "$list"
    done
  done
done

run_case() {
  IFS=$'\t' read -r name stress seed sets <<< "$1"
  dir=$out/${name}_${stress}kPa_seed${seed}
  [ -f "$dir/summary.json" ] && return 0
  # A run cut off (by a stop of the whole script) continues from its checkpoint.
  again=--overwrite
  [ -f "$dir/checkpoint.h5" ] && again=--resume
  # shellcheck disable=SC2086 # the sets are separate arguments
  if "$shearbox" run "$here/resources/configs/calibration_${stress}kPa_x3.toml" \
       --set specimen.seed="$seed" --set test.shear_displacement="$shear" \
       --set "test.snapshot_displacements=[0.0]" $sets --out "$dir" -q -j 1 "$again" \
       >> "$dir.log" 2>&1; then
    "$shearbox" info --json "$dir/results.h5" > "$dir/summary.json.tmp" && mv "$dir/summary.json.tmp" "$dir/summary.json"
    echo "done $name $stress kPa seed $seed"
  else
    echo "FAILED $name $stress kPa seed $seed (see $dir.log)" >&2
  fi
}
export -f run_case
export out here shearbox shear
tr '\n' '\0' < "$list" | xargs -0 -P "$jobs" -I{} bash -c 'run_case "$1"' _ {}

python3 - "$out" <<'PY'
import json, pathlib, statistics, sys
out = pathlib.Path(sys.argv[1])
rows = {}
for f in sorted(out.glob("*/summary.json")):
    name, stress, seed = f.parent.name.rsplit("_", 2)
    rows.setdefault((name, int(stress[:-3])), []).append(json.loads(f.read_text())["summary"])
features = [("n0", "initial_porosity", 1), ("peak tau/sn", "peak_stress_ratio", 1), ("u_peak mm", "peak_displacement_m", 1e3),
            ("resid tau/sn", "residual_stress_ratio", 1), ("contraction mm", "max_contraction_m", 1e3),
            ("max dv/du", "max_dilation_rate", 1), ("final dv mm", "final_vertical_displacement_m", 1e3)]
def cell(values):
    values = [v for v in values if v is not None]  # older summaries lack n0
    if not values:
        return "–"
    if len(values) < 2:
        return f"{values[0]:.3f}"
    return f"{statistics.mean(values):.3f} ± {statistics.stdev(values):.3f}"
lines = ["| case | σn kPa | seeds | " + " | ".join(f[0] for f in features) + " |",
         "|---" * (3 + len(features)) + "|"]
for (name, stress) in sorted(rows, key=lambda k: (k[0] != "none", k[0], k[1])):
    runs = rows[(name, stress)]
    lines.append(f"| {name} | {stress} | {len(runs)} | " +
                 " | ".join(cell([r[key] * scale if key in r else None for r in runs]) for _, key, scale in features) + " |")
table = "\n".join(lines)
(out / "signature.md").write_text(table + "\n")
print(table)
PY
