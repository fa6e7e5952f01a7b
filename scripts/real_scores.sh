#!/usr/bin/env bash
# Tracks every static-sensor real recording of ../shared/data with the
# default options and prints two tables, development and validation (the
# split is in docs/tracking.md: tune on development only). Per recording:
# unique confirmed tracks (and the label where there is one), the most
# confirmed tracks at once, the longest stay of one confirmed track on
# static structure measured against the site's evidence grid, and the same
# against the learnt per-beam background (the measure before the grid).
#   scripts/real_scores.sh [extra laflector-tracker arguments]
#   BUILD_DIR=build DATA_DIR=../shared/data OUT_DIR=/tmp/real SETS="development validation"
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/bin"
data="${DATA_DIR:-$root/../shared/data}"
out="${OUT_DIR:-$(mktemp -d /tmp/laflector-real.XXXXXX)}"
sets="${SETS:-development validation}"
mkdir -p "$out"
[ -d "$data/ros1" ] || { echo "real_scores.sh: no recordings in $data" >&2; exit 1; }
printf 'sensors:\n  - name: lidar\n' > "$out/site.yaml"
printf 'name: two_lasers\nsensors:\n  - name: front_laser\n    topic: front_laser_link\n  - name: back_laser\n    topic: back_laser_link\n' \
  > "$out/two_lasers_site.yaml"
labels="$data/labels/counting_unique_people.csv"
# The split (docs/tracking.md, "Development and validation recordings").
development="counting_example1 counting_example2 counting_example3 counting_example4 stationary_legs_2to4_people stationary_populated_1 corridor_sick_walkers"
validation="counting_example5 counting_example6 counting_example7 counting_example8 stationary_populated_2 stationary_populated_3 two_lasers_walkers"
one() {  # name [extra ...]
  local name=$1 input site=$out/site.yaml
  shift
  case $name in
    counting_example*) input=$data/ros2/$name ;;
    two_lasers_walkers)
      input=$data/ros1/$name.bag site=$out/two_lasers_calibrated.yaml
      [ -f "$site" ] || "$bin/laflector-calibrate" --site "$out/two_lasers_site.yaml" --input "$input" --out "$site" > /dev/null ;;
    *) input=$data/ros1/$name.bag ;;
  esac
  "$bin/laflector-tracker" --site "$site" --input "$input" --tracks-csv "$out/$name.csv" \
    --summary-json "$out/$name.json" --quiet "$@" 2> /dev/null
  python3 - "$out/$name.json" "$name" "$labels" << 'PY'
import csv, json, sys
j = json.load(open(sys.argv[1]))
label = {r["bag"]: r["unique_people"] for r in csv.DictReader(open(sys.argv[3]))}.get(sys.argv[2], "-")
at = j["max_on_static_at_m"]
print("%-28s %6d %5s %8d %9.2f %10.2f   track %d at (%.2f, %.2f)"
      % (sys.argv[2], j["unique_tracks"], label, j["max_concurrent"], j["max_on_static_s"],
         j["max_on_background_s"], j["max_on_static_track"], at[0], at[1]))
PY
}
for set in $sets; do
  echo "== $set"
  echo "recording                    unique label  at once  static[s]  backgr.[s]  longest stay on static structure"
  for name in ${!set}; do one "$name" "$@"; done
done
echo "outputs: $out"
