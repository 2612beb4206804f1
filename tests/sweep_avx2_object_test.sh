#!/usr/bin/env bash
# A vector kernel's object file (core/engine/sweep_avx2.cpp built with -mavx2, sweep_avx512.cpp
# with -mavx512f) must define no weak symbol: an inline function compiled there and kept by the
# linker would run those instructions for every caller, also on a CPU without them. Only its own
# functions and the exception personality reference are allowed.
#   tests/sweep_avx2_object_test.sh OBJECT FUNCTION    (FUNCTION: one it must define)
set -euo pipefail
object=$1 function=$2
[ -f "$object" ] || { echo "no object file $object"; exit 1; }
weak=$(nm -C "$object" | awk '$2 ~ /^[WVuw]$/ && $3 != "DW.ref.__gxx_personality_v0"')
if [ -n "$weak" ]; then
  echo "the vector kernels' object defines weak symbols another file may share:"
  echo "$weak"
  exit 1
fi
nm -C "$object" | grep -qF " T $function(" ||
  { echo "the object does not define $function"; exit 1; }
echo "no weak symbols in $object"
