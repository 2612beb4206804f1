#!/usr/bin/env bash
# Exports one simulated test as a blind lab's: the CSV of the diagnosis' lab format with Gaussian
# reading noise (1 kPa on the shear stress, 5 um on the cap, fixed by NOISE_SEED) and, beside it,
# the dataset.toml of what a lab would know (the box, the x3 grains, the speed, that uncertainty).
# Used by make_sets.sh (shearbox's curves.csv) and liggghts/make_sets.sh (shear.in's output):
# the source's columns are found by name.
#
#   export_lab_test.sh SOURCE.csv NOISE_SEED LAB_DIR TEST_NAME    (writes LAB_DIR/TEST_NAME.csv)
set -euo pipefail
source=$1 seed=$2 lab=$3 name=$4
mkdir -p "$lab"
awk -F, -v seed="$seed" '
  function gauss() { return sqrt(-2 * log(1 - rand())) * cos(6.283185307179586 * rand()) }
  BEGIN { srand(seed); OFS = "," }
  NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
            print "shear_displacement_mm,shear_stress_kPa,vertical_displacement_mm,normal_stress_kPa"; next }
  { printf "%.4f,%.3f,%.4f,%.3f\n", $col["shear_displacement_mm"], $col["shear_stress_kPa"] + 1.0 * gauss(),
           $col["vertical_displacement_mm"] + 0.005 * gauss(), $col["normal_stress_kPa"] }
' "$source" > "$lab/$name.csv"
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
