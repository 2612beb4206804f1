#!/usr/bin/env bash
# Installs shearbox's dependencies (Debian 12 packages), builds it, and runs the default example.
#   scripts/setup.sh               install, build, run resources/configs/calibration_160kPa_x3.toml
#   scripts/setup.sh --no-example  install and build only (what CI uses)
set -euo pipefail
cd "$(dirname "$0")/.."

run_example=1
[[ "${1:-}" == "--no-example" ]] && run_example=0

packages=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libtomlplusplus-dev
          libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
          # the AVX2 pair kernel: portable SIMD, header-only
          libxsimd-dev
          # `mpirun -np N shearbox study`: OpenMPI
          libopenmpi-dev openmpi-bin
          # figures and the desktop app: VTK with its Qt support, OSMesa for rendering with no
          # display, Xvfb for the window tests
          qtbase5-dev libvtk9-dev libvtk9-qt-dev libosmesa6-dev libegl-dev xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  # Debian 12's libvtk9-dev needs python3-vtk9, which conflicts with ParaView's python3-paraview.
  if [[ " ${missing[*]} " == *" libvtk9-dev "* ]] &&
     dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
    echo "error: libvtk9-dev cannot be installed beside python3-paraview (a Debian package conflict)." >&2
    echo "       Remove it first with: apt-get remove python3-paraview   (ParaView itself stays)" >&2
    exit 1
  fi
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
