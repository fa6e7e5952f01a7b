#!/usr/bin/env bash
# The main job on built-in data (no ../shared needed). Output in ${1:-demo_out}/.
# The full chain on a simulated multi-sensor scene: laflector-sim makes the
# scans (4 LiDARs, 6 people, 60 s), laflector-tracker tracks them exactly as
# outside tools run it, laflector-eval scores the tracks against the ground
# truth; the tracks CSV, the summary and a picture stay in OUT_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
# The apps this script runs (./laflector demo builds only these): keep in step with the calls below.
apps="laflector-sim laflector-calibrate laflector-tracker laflector-eval laflector-view laflector-report"
if [ "${1:-}" = "--apps" ]; then echo "$apps"; exit 0; fi
out="${1:-demo_out}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
bin="$PWD/build/bin"

echo "demo: simulating scenario 'multi' (sim_lab 10x8 m, 4 sensors, 6 people, 60 s)"
"$bin/laflector-sim" --scenario multi --run 1 --out "$out/sim"

# Calibrate the scene first: the site file loses every pose but the first
# sensor's (which fixes the frame, so tracks stay comparable with the ground
# truth); laflector-calibrate finds the others and prints its errors vs truth.
echo "demo: calibrating the 4 LiDARs from the recording (poses removed from the site file)"
awk '/^ *pose:/ { if (seen++) next } { print }' "$out/sim/site.yaml" > "$out/site_uncalibrated.yaml"
"$bin/laflector-calibrate" --site "$out/site_uncalibrated.yaml" --input "$out/sim/scans.lcmlog" \
  --out "$out/calibrated/site.yaml" --report-json "$out/calibrated/report.json" --truth "$out/sim/site.yaml"

echo "demo: tracking $out/sim/scans.lcmlog with the calibrated site"
"$bin/laflector-tracker" --site "$out/calibrated/site.yaml" --input "$out/sim/scans.lcmlog" \
  --options maps/tracker_sim.yaml --tracks-csv "$out/tracks.csv" --summary-json "$out/tracker_summary.json" --tracks-png "$out/tracks.png"

echo "demo: scoring the tracks against the simulator's ground truth"
"$bin/laflector-eval" --gt "$out/sim/gt_tracks.csv" --tracks "$out/tracks.csv" --exclude-unseen --exclude-sitting \
  --json "$out/eval.json"

echo "demo: outputs in $out: calibrated/ (site.yaml, map, site_overlay.png, report.json), tracks.csv, tracks.png (tracks over the learnt background), tracker_summary.json, eval.json, sim/"

# Views and reports: the same simulated lab, tracked by the viewer on the fly
# (true poses), drawn to a video and PNG snapshots, and the analytics report of
# those tracks (open $out/report/index.html).
sim="$out/sim"
"$bin/laflector-view" --site "$sim/site.yaml" --input "$sim/scans.lcmlog" --render "$out/view/multi.mp4" \
  --snapshots "$out/view" --snapshot-every 10 --save-tracks "$out/view/tracks.csv"
"$bin/laflector-report" --site "$sim/site.yaml" --tracks "$out/view/tracks.csv" --out "$out/report"
echo "demo: video $out/view/multi.mp4, pictures $out/view/snapshot_*.png, report $out/report/index.html"
