#!/usr/bin/env bash
# Configures (Release, Ninja) into build/ and builds the given targets (default: everything,
# tests and benchmarks included); apps land in build/bin/.
#   scripts/build.sh                      everything (./laflector build, ./laflector test)
#   scripts/build.sh laflector-sim ...    only those targets and what they need (./laflector demo)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${LAFLECTOR_JOBS:-$(nproc)}"
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j "$jobs" "${targets[@]}"
