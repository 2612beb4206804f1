#!/usr/bin/env bash
# Installs shearbox's dependencies (Debian 12 packages), builds it, and runs the default example.
#   scripts/setup.sh               install, build, run resources/configs/calibration_160kPa_x3.toml
#   scripts/setup.sh --no-example  install and build only (what CI uses)
set -euo pipefail
cd "$(dirname "$0")/.."

run_example=1
[[ "${1:-}" == "--no-example" ]] && run_example=0

packages=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libtomlplusplus-dev
          libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

if ((run_example)); then
  out=results/calibration_160kPa_x3
  if [[ -e "$out/results.h5" ]]; then
    echo "example result already exists in $out (shearbox never overwrites results unless asked)"
  else
    ./build/app/shearbox run resources/configs/calibration_160kPa_x3.toml --out "$out"
    ./build/app/shearbox info "$out/results.h5"
  fi
fi
