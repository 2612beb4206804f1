#!/usr/bin/env bash
# Runs the gap diagnosis on every blind lab folder made by make_sets.sh, without telling it
# anything, then scores the diagnoses against the answer key (score.py): the confusion table of
# the true effect against the one ranked first, and the held-out gap before and after.
#
#   bench/gap_blind/run_benchmark.sh OUT     (OUT as given to make_sets.sh; SHEARBOX, JOBS, CACHE)
# Writes OUT/diagnoses/setNN/ (gap.json, index.html) and OUT/benchmark.md.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$(cd "$1" && pwd)
shearbox=${SHEARBOX:-$root/build/app/shearbox}
cache=${CACHE:-$out/cache}
for lab in "$out"/labs/*/; do
  set=$(basename "$lab")
  [[ -e "$out/diagnoses/$set/gap.json" ]] && continue
  echo "== $set"
  "$shearbox" gap "$lab" --out "$out/diagnoses/$set" --cache "$cache" --jobs "${JOBS:-2}" --threads 1 \
    --rerun-held-out-only -q || echo "$set: the diagnosis failed (exit $?)"
done
# The scorer is the only part that reads the answer key.
python3 "$here/score.py" "$here/truth/answers.csv" "$out/diagnoses" > "$out/benchmark.md"
cat "$out/benchmark.md"
