#!/usr/bin/env bash
# Scores laflector-tracker on the simulator's scenarios, runs 1-5, Kalman and
# particle filter: simulate -> track (maps/tracker_sim.yaml) -> laflector-eval
# --exclude-unseen --exclude-sitting. One line per scenario, run and model.
#   scripts/tracker_scores.sh [scenario ...]     (default: all eight)
#   BUILD_DIR=build MODELS="kalman particle" OUT_DIR=/tmp/scores
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/bin"
out="${OUT_DIR:-$(mktemp -d /tmp/laflector-scores.XXXXXX)}"
models="${MODELS:-kalman particle}"
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(single two crossing behind multi crowd standing faults)
for s in "${scenarios[@]}"; do
  for run in 1 2 3 4 5; do
    d="$out/$s$run"
    [ -f "$d/gt_tracks.csv" ] || "$bin/laflector-sim" --scenario "$s" --run "$run" --out "$d" > /dev/null
    for m in $models; do
      t0=$(date +%s.%N)
      "$bin/laflector-tracker" --site "$d/site.yaml" --input "$d/scans.lcmlog" --tracks-csv "$d/tracks_$m.csv" \
        --options "$root/maps/tracker_sim.yaml" --model "$m" --quiet 2> /dev/null
      t1=$(date +%s.%N)
      "$bin/laflector-eval" --gt "$d/gt_tracks.csv" --tracks "$d/tracks_$m.csv" --exclude-unseen --exclude-sitting \
        --json "$d/eval_$m.json" --quiet
      python3 - "$d/eval_$m.json" "$s" "$run" "$m" "$t0" "$t1" << 'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["paper"]
fails = "/".join("0" if p[k] else "1" for k in ("positioning_pass", "classification_pass", "identification_pass"))
print("%-8s run %s %-8s MOTA %.3f IDF1 %.3f IDSW %3d  paper pos/cls/id failures %s  track %.1f s"
      % (sys.argv[2], sys.argv[3], sys.argv[4], j["mota"], j["idf1"], j["id_switches"], fails,
         float(sys.argv[6]) - float(sys.argv[5])))
EOF
    done
  done
done
