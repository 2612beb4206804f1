#!/bin/bash
# How long the real-size reference test takes (issue 12's goal: the 160 kPa calibration test, the
# paper's conditions, within 60 minutes on 2 cores), projected from a measured fraction: the whole
# preparation (generation, equilibration, consolidation) and the first SHEAR_MM of the shear, run
# for real; the rest of the shear at the measured shear rate. The shear rate hardly changes along
# the curve (the same grains, the same contacts per grain), so the projection is good to the noise
# of the machine; compare builds only within one invocation of this script each, on a quiet machine.
#
#   bench/real_size_projection.sh [--shearbox PATH] [--work DIR] [--shear-mm MM] [--threads N]
#                                 [--config FILE]
#
# Prints the measured preparation and shear rates and the projection, and writes them to
# WORK/projection.json.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
shearbox=""
work="$root/build/bench-real-size"
shear_mm=0.4
threads=2
config="$root/resources/configs/calibration_160kPa.toml"

while [ $# -gt 0 ]; do
  case "$1" in
    --shearbox) shearbox="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --shear-mm) shear_mm="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "real_size_projection.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if [ -z "$shearbox" ]; then
  for candidate in "$root/build/app/shearbox" "$root/build/shearbox"; do
    if [ -x "$candidate" ]; then shearbox="$candidate"; break; fi
  done
fi
if [ -z "$shearbox" ] || [ ! -x "$shearbox" ]; then
  echo "real_size_projection.sh: no shearbox binary (build it, or pass --shearbox PATH)" >&2
  exit 2
fi
if [ ! -f "$config" ]; then
  echo "real_size_projection.sh: no configuration '$config'" >&2
  exit 2
fi
mkdir -p "$work"
printf '*\n' > "$work/.gitignore"

# The full test's shear displacement: the configuration's, else shearbox's default (the run
# below shortens it).
"$shearbox" params --format toml > "$work/defaults.toml"
"$shearbox" run "$config" --out "$work/run" --overwrite -j "$threads" -q \
  --set "test.shear_displacement=${shear_mm}mm" --set 'test.snapshot_displacements=[0]'
"$shearbox" info --json "$work/run/results.h5" > "$work/run/info.json"

python3 - "$work" "$config" <<'EOF'
import json, sys, tomllib
work, config = sys.argv[1], sys.argv[2]
info = json.load(open(f"{work}/run/info.json"))
def shear_displacement(path):
    with open(path, "rb") as f:
        return tomllib.load(f).get("test", {}).get("shear_displacement")
full_shear_m = shear_displacement(config) or shear_displacement(f"{work}/defaults.toml")
velocity = info["parameters"]["test.shear_velocity"]
dt = info["time_step_s"]
particles = info["particles"]
prep_s, prep_steps = info["preparation_seconds"], info["preparation_steps"]
if info["status"] != "complete" or prep_steps <= 0:
    sys.exit(f"real_size_projection.sh: the run did not finish its shear ({info['status']})")
shear_steps = info["steps"] - prep_steps
shear_s = info["wall_seconds"] - prep_s
rate = shear_steps / shear_s
full_steps = full_shear_m / velocity / dt
projected_shear_s = full_steps / rate
total_s = prep_s + projected_shear_s
out = {
    "particles": particles,
    "threads": info["threads"],
    "time_step_s": dt,
    "preparation_seconds": prep_s,
    "preparation_steps": prep_steps,
    "measured_shear_steps": shear_steps,
    "measured_shear_seconds": shear_s,
    "shear_steps_per_second": rate,
    "particle_steps_per_second": rate * particles,
    "full_shear_steps": full_steps,
    "projected_shear_seconds": projected_shear_s,
    "projected_total_seconds": total_s,
}
json.dump(out, open(f"{work}/projection.json", "w"), indent=2)
print(f"{particles} particles, {info['threads']} threads, dt {dt:.3g} s")
print(f"preparation   {prep_s / 60:6.1f} min  ({prep_steps} steps, {prep_steps / prep_s:.0f} steps/s)")
print(f"shear so far  {shear_s / 60:6.1f} min  ({shear_steps} steps, {rate:.0f} steps/s, "
      f"{rate * particles:.3g} particle-steps/s)")
print(f"full shear    {projected_shear_s / 60:6.1f} min  ({full_steps:.3g} steps to {full_shear_m * 1e3:g} mm)")
print(f"projected     {total_s / 60:6.1f} min  (goal: 60)")
EOF
