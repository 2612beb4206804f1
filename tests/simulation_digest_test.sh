#!/usr/bin/env bash
# The simulation digest (cmake/engine_digest.cmake with EXCLUDE=^core/gap/), which keys the gap
# diagnosis' signature cache, changes with any simulation source and not with the diagnosis' own:
# computed on a copy of core/ before and after an edit of each.
#   tests/simulation_digest_test.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$source_dir/core" "$work/core"
digest() {
  cmake -DSOURCE_DIR="$work" -DOUTPUT="$work/d.hpp" -DSETTINGS=test -DMACRO=D "-DEXCLUDE=^core/gap/" \
        -P "$source_dir/cmake/engine_digest.cmake"
  sed -n 's/#define D "\(.*\)"/\1/p' "$work/d.hpp"
}
before=$(digest)
[ ${#before} -eq 64 ] || { echo "no digest: '$before'"; exit 1; }
echo "// an edit of the diagnosis" >> "$work/core/gap/gap_signature.cpp"
[ "$(digest)" = "$before" ] || { echo "an edit of core/gap changed the simulation digest"; exit 1; }
echo "// an edit of the engine" >> "$work/core/integrate/time_step.cpp"
[ "$(digest)" != "$before" ] || { echo "an edit of core/integrate left the simulation digest"; exit 1; }
echo "the simulation digest ignores core/gap and follows core/integrate"
