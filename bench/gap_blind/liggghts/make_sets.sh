#!/usr/bin/env bash
# Makes the blind benchmark's lab data sets of a second engine, LIGGGHTS 3.8 (README.md): the
# same x3 grains, box and speed as the shearbox sets, but another code's contact laws, damping,
# walls, cap and preparation. Each set of ../truth/liggghts_sets.csv is run at 40, 80 and 160 kPa
# (shear.in) on one packing and exported as make_sets.sh exports its sets (../export_lab_test.sh).
#
#   bench/gap_blind/liggghts/make_sets.sh OUT     (needs liggghts and /usr/bin/python3 with numpy)
# Writes OUT/liggghts_runs/SET_STRESS.{csv,screen} (a finished run is not run again) and
# OUT/labs/SET/.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$(mkdir -p "$1" && cd "$1" && pwd)
runs=$out/liggghts_runs
mkdir -p "$runs"
cp "$here/shear.in" "$runs/"
(cd "$runs" && /usr/bin/python3 "$here/box_meshes.py" 0.06 0.024 0.075 0.012 .)
# x3 grains (the reference's 1.2-2.15 mm), packing seed 101 as the shearbox sets
[[ -e "$runs/grains.data" ]] || (cd "$runs" && /usr/bin/python3 "$here/grains.py" 101 grains.data \
  --dmin 3.6e-3 --dmax 6.45e-3 --phigen 0.33 > /dev/null)
# k_n = pi r E*/2 of the mean grain (shearbox's pi r^2 E*/(R1 + R2), E* 2 GPa), k_t = k_n; viscous
# normal damping at about 0.3 of critical for the mean pair; dt 5e-7 s, a fifth of the smallest
# grain's sqrt(m/k_n)
model="-var kn 7.85e6 -var gn 1.8e5 -var dt 5e-7 -var v 0.01 -var shear 5e-3 -var nsettle 200000 -var npress 100000 -var nhold 60000"

tail -n +2 "$here/../truth/liggghts_sets.csv" | while IFS=, read -r set mu mur muw mus murs; do
  for stress in 40 80 160; do
    run=$runs/${set}_${stress}
    if [[ ! -s $run.csv || $(wc -l < "$run.csv") -lt 200 ]]; then
      (cd "$runs" && liggghts -in shear.in -var data grains.data -var out "$run.csv" -var sigma "${stress}000" \
        -var mu "$mu" -var mur "$mur" -var muw "$muw" -var mus "$mus" -var murs "$murs" $model \
        -screen "$run.screen" > /dev/null)
    fi
  done
  # A set is exported whole, once its three tests have run: a diagnosis started meanwhile must
  # not see a lab of fewer stresses.
  for stress in 40 80 160; do
    run=$runs/${set}_${stress}
    noise_seed=$(( $(printf '%d' "'${set: -1}") * 1000 + stress ))   # fixed per set and stress
    "$here/../export_lab_test.sh" "$run.csv" "$noise_seed" "$out/labs/$set" "test_${stress}kPa"
  done
done
echo "lab folders in $out/labs"
