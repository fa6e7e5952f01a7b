#!/usr/bin/env bash
# Calibration on the hard simulated layouts of issue 18 (corridors, open
# halls, a symmetric room, sensors sharing little structure): 3 LiDARs, no
# prior, 3 people walking for 40 s, runs 1-5, people walking at random and
# walking between the sensors. One row per sensor (error against the true
# pose, the report's verdict) and a SUMMARY line per layout and walk.
#   scripts/calibration_scores.sh [layout ...]   (default: all six)
#   BUILD_DIR=build RUNS=5 FIRST_RUN=1 WALKS=random,between
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/tests/calibration_hard_layouts_test"
[ -x "$bin" ] || { echo "build it first: cmake --build build --target calibration_hard_layouts_test" >&2; exit 1; }
layouts="$(IFS=,; echo "$*")"
CALIB_HARD_LAYOUTS="$layouts" CALIB_HARD_RUNS="${RUNS:-5}" CALIB_HARD_FIRST_RUN="${FIRST_RUN:-1}" CALIB_HARD_WALKS="${WALKS:-random,between}" \
  "$bin" --gtest_also_run_disabled_tests --gtest_filter='HardLayouts.DISABLED_SweepFromEnvironment' |
  grep -v '^\[\|^Running main\|^Note: Google Test' || true
