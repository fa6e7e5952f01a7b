#!/usr/bin/env bash
# Tracks every static-sensor recording of ../shared/data with the default
# options and prints, per recording, the unique confirmed tracks and the
# longest stay of one confirmed track on static structure (issue 5's two
# real-recording figures), then the counting labels.
#   scripts/real_scores.sh [extra laflector-tracker arguments]
#   BUILD_DIR=build DATA_DIR=../shared/data OUT_DIR=/tmp/real
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/bin"
data="${DATA_DIR:-$root/../shared/data}"
out="${OUT_DIR:-$(mktemp -d /tmp/laflector-real.XXXXXX)}"
mkdir -p "$out"
[ -d "$data/ros1" ] || { echo "real_scores.sh: no recordings in $data" >&2; exit 1; }
printf 'sensors:\n  - name: lidar\n' > "$out/site.yaml"
printf 'name: two_lasers\nsensors:\n  - name: front_laser\n    topic: front_laser_link\n  - name: back_laser\n    topic: back_laser_link\n' \
  > "$out/two_lasers_site.yaml"
[ -f "$out/two_lasers_calibrated.yaml" ] || "$bin/laflector-calibrate" --site "$out/two_lasers_site.yaml" \
  --input "$data/ros1/two_lasers_walkers.bag" --out "$out/two_lasers_calibrated.yaml" > /dev/null
one() {  # name input site [extra ...]
  local name=$1 input=$2 site=$3
  shift 3
  "$bin/laflector-tracker" --site "$site" --input "$input" --tracks-csv "$out/$name.csv" \
    --summary-json "$out/$name.json" --quiet "$@" 2> /dev/null
  python3 - "$out/$name.json" "$name" << 'PY'
import json, sys
j = json.load(open(sys.argv[1]))
at = j["max_on_static_at_m"]
print("%-28s unique %3d  on static %.2f s (track %d at %.2f, %.2f)"
      % (sys.argv[2], j["unique_tracks"], j["max_on_static_s"], j["max_on_static_track"], at[0], at[1]))
PY
}
for b in stationary_legs_2to4_people stationary_populated_1 stationary_populated_2 stationary_populated_3 \
         corridor_sick_walkers; do
  one "$b" "$data/ros1/$b.bag" "$out/site.yaml" "$@"
done
one two_lasers_walkers "$data/ros1/two_lasers_walkers.bag" "$out/two_lasers_calibrated.yaml" "$@"
for i in 1 2 3 4 5 6 7 8; do one "counting_example$i" "$data/ros2/counting_example$i" "$out/site.yaml" "$@"; done
echo "labels: $(tail -n +2 "$data/labels/counting_unique_people.csv" | tr '\n' ' ')"
echo "outputs: $out"
