#!/usr/bin/env bash
# The AVX2 kernels' object file (core/engine/sweep_avx2.cpp, built with -mavx2) must define
# no weak symbol: an inline function compiled there and kept by the linker would run AVX2
# instructions for every caller, also on a CPU without them. Only its own two functions and the
# exception personality reference are allowed.
#   tests/sweep_avx2_object_test.sh OBJECT
set -euo pipefail
object=$1
[ -f "$object" ] || { echo "no object file $object"; exit 1; }
weak=$(nm -C "$object" | awk '$2 ~ /^[WVuw]$/ && $3 != "DW.ref.__gxx_personality_v0"')
if [ -n "$weak" ]; then
  echo "the AVX2 kernels' object defines weak symbols another file may share:"
  echo "$weak"
  exit 1
fi
nm -C "$object" | grep -q " T shearbox::sweep_avx2::sum_own_pairs" ||
  { echo "the object does not define shearbox::sweep_avx2::sum_own_pairs"; exit 1; }
echo "no weak symbols in $object"
