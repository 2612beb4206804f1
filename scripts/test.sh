#!/usr/bin/env bash
# Runs the test suite (GoogleTest and QTest through CTest; window tests under xvfb-run) on the
# build made by scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 1200
