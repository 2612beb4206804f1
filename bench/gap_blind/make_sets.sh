#!/usr/bin/env bash
# Makes the blind benchmark's synthetic lab data sets (README.md): runs the answer key's study
# (truth/sets.toml) and exports each set as a lab folder the diagnosis reads like any lab's:
# one CSV per normal stress with reading noise added (shear stress 1 kPa, vertical displacement
# 5 um, one standard deviation, Gaussian, fixed noise seed) and a dataset.toml that says what a
# lab would know (the box, the grains, the speed, the reading uncertainty) and nothing else.
#
#   bench/gap_blind/make_sets.sh OUT      (SHEARBOX: the binary, default build/app/shearbox; JOBS)
# Writes OUT/runs (the simulations; resumable) and OUT/labs/setNN/.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$(mkdir -p "$1" && cd "$1" && pwd)
shearbox=${SHEARBOX:-$root/build/app/shearbox}
# EXPORT_ONLY=1: export the sets whose tests are complete, without running anything.
[[ "${EXPORT_ONLY:-0}" == 1 ]] || "$shearbox" study "$here/truth/sets.toml" --out "$out/runs" --jobs "${JOBS:-2}" --threads 1

for case in "$out"/runs/cases/blind/*/; do
  grep -q "status = 'complete'" "$case/status.toml" 2>/dev/null || continue
  name=$(basename "$case")            # setNN_normal_stress=40000_seed=101
  set=${name%%_*}
  stress=$(echo "$name" | sed -E 's/.*normal_stress=([0-9]+).*/\1/')
  lab="$out/labs/$set"
  mkdir -p "$lab"
  noise_seed=$((10#${set#set} * 1000 + stress / 1000))   # fixed per set and stress
  # curves.csv: shear_displacement_mm,shear_stress_kPa,normal_stress_kPa,vertical_displacement_mm,...
  awk -F, -v seed="$noise_seed" '
    function gauss() { return sqrt(-2 * log(1 - rand())) * cos(6.283185307179586 * rand()) }
    BEGIN { srand(seed); OFS = "," }
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
              print "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa"; next }
    { printf "%.4f,%.3f,%.4f,%.3f\n", $col["shear_displacement_mm"], $col["shear_stress_kPa"] + 1.0 * gauss(),
             $col["vertical_displacement_mm"] + 0.005 * gauss(), $col["normal_stress_kPa"] }
  ' "$case/curves.csv" > "$lab/test_$((stress / 1000))kPa.csv"
  cat > "$lab/dataset.toml" <<TOML
# What the lab knows of its tests.
[box]
length = 0.06
width = 0.06
height = 0.024

[specimen]
diameter_min = 1.2e-3
diameter_max = 2.15e-3
scale = 3.0

[test]
shear_velocity = 0.01

[uncertainty]
shear_stress_kPa = 1.0
vertical_displacement_mm = 0.005
TOML
done
echo "lab folders in $out/labs"
