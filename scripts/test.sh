#!/usr/bin/env bash
# The whole test suite: build (Release, tests included) and run every test with CTest.
#   scripts/test.sh                 all tiers
#   scripts/test.sh -L physics      one tier (unit, physics, regression), any ctest arguments
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSEEDBED_BUILD_TESTS=ON
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs" "$@"
