#!/usr/bin/env bash
# Makes the blind benchmark's synthetic lab data sets (README.md): runs the answer key's study
# (truth/sets.toml) and exports each set as a lab folder the diagnosis reads like any lab's
# (export_lab_test.sh): one CSV per normal stress with reading noise added and a dataset.toml
# that says what a lab would know and nothing else.
#
#   bench/gap_blind/make_sets.sh OUT      (SHEARBOX: the binary, default build/app/shearbox; JOBS)
# Writes OUT/runs (the simulations; resumable) and OUT/labs/setNN/. LAB_SEEDS="101 102 103" makes
# each set on several lab packings: seed 101's folder is setNN as before, another seed's setNN_sK
# (its reading noise drawn with K x 100000 added to the noise seed).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$(mkdir -p "$1" && cd "$1" && pwd)
shearbox=${SHEARBOX:-$root/build/app/shearbox}
# EXPORT_ONLY=1: export the sets whose tests are complete, without running anything.
study=$here/truth/sets.toml
lab_seeds=${LAB_SEEDS:-101}
if [[ "$lab_seeds" != 101 ]]; then # the same study on other packings, its base made absolute
  study=$out/sets.toml
  sed -E -e "s|^seeds = \[101\]|seeds = [$(echo $lab_seeds | sed 's/ /, /g')]|" \
      -e "s|^base = \"(.*)\"|base = \"$here/truth/\1\"|" "$here/truth/sets.toml" > "$study"
fi
[[ "${EXPORT_ONLY:-0}" == 1 ]] || "$shearbox" study "$study" --out "$out/runs" --jobs "${JOBS:-2}" --threads 1

for case in "$out"/runs/cases/blind/*/; do
  grep -q "status = 'complete'" "$case/status.toml" 2>/dev/null || continue
  name=$(basename "$case")            # setNN_normal_stress=40000_seed=101
  set=${name%%_*}
  seed=${name##*seed=}
  stress=$(echo "$name" | sed -E 's/.*normal_stress=([0-9]+).*/\1/')
  noise_seed=$((10#${set#set} * 1000 + stress / 1000))   # fixed per set and stress
  lab=$set
  if [[ "$seed" != 101 ]]; then lab=${set}_s$seed; noise_seed=$((noise_seed + seed * 100000)); fi
  "$here/export_lab_test.sh" "$case/curves.csv" "$noise_seed" "$out/labs/$lab" "test_$((stress / 1000))kPa"
done
echo "lab folders in $out/labs"
