#!/usr/bin/env bash
# Scores laflector-tracker on the simulator's scenes: simulate -> track
# (maps/tracker_sim.yaml, as the demo runs it) -> laflector-eval
# --exclude-unseen --exclude-sitting. One line per scene and model: MOTA,
# IDF1, ID switches, the paper criteria's failures, and the recall of the
# people who stand for the whole window (min/mean over them; laflector-eval's
# standing_recall).
#   scripts/tracker_scores.sh [--seed S] [scenario ...]   built-in scenarios, runs 1-5 (default: all)
#   scripts/tracker_scores.sh [--seed S] robot robot_empty the moving platform (docs/platform.md): the site the
#                                                          simulator writes (odometry, localized in the world's map);
#                                                          robot_empty: the confirmed tracks (there should be none)
#   scripts/tracker_scores.sh person_following             ../shared/data/ros1/person_following_outdoor.bag.zip (a
#                                                          moving laser, no odometry: scan matching), scored in the
#                                                          laser frame against its labels, then against each half
#                                                          (labels before / from 360 s after the first one: the
#                                                          development and validation halves, docs/platform.md)
#   scripts/tracker_scores.sh [--seed S] trajectories     every ../shared/data/trajectories/*_obsmat.txt,
#                                                          its densest 60 s, 4 LiDARs (+ one window of
#                                                          seq_hotel where three people stand throughout)
# Environment: BUILD_DIR=build  MODELS="kalman particle" (trajectories: kalman)  RUNS="1 2 3 4 5"
#   OUT_DIR=/tmp/scores (kept; a scene already simulated there is reused)  DATA_DIR=../shared/data
#   SENSORS=4 (trajectories)  TRACKER_ARGS="..." (extra laflector-tracker flags)  SIM_ARGS="..." (extra
#   laflector-sim flags for the built-in scenarios, e.g. "--no-odometry" or "--exact-odometry" for robot)
#   REFERENCE=1 (default): each scene's empty_scans.lcmlog (10 s of the empty site before the scene)
#   becomes the site's empty-site reference as a user makes one (laflector-map --reference, written to
#   DIR/reference with the site DIR/site_reference.yaml), and the scene is tracked with it; 0: without
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${BUILD_DIR:-$root/build}/bin"
out="${OUT_DIR:-$(mktemp -d /tmp/laflector-scores.XXXXXX)}"
mkdir -p "$out"
data="${DATA_DIR:-$root/../shared/data}"
seed=0
scenes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seed) seed="$2"; shift 2 ;;
    --seed=*) seed="${1#--seed=}"; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) scenes+=("$1"); shift ;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || scenes=(single two crossing behind multi crowd standing faults pairs queue groups closepass)

# score DIR LABEL MODEL: track DIR's scans with MODEL, score them, print one line.
score() {
  local d="$1" label="$2" m="$3" t0 t1 site="$1/site.yaml"
  # A platform's sensors move: an empty-site reference (one view per beam) means nothing for them.
  if [ "${REFERENCE:-1}" = 1 ] && [ -f "$d/empty_scans.lcmlog" ] && ! grep -q '^platform:' "$d/site.yaml"; then
    [ -f "$d/site_reference.yaml" ] || "$bin/laflector-map" --site "$d/site.yaml" --input "$d/empty_scans.lcmlog" \
      --out "$d/reference" --reference --site-out "$d/site_reference.yaml" --quiet > /dev/null
    site="$d/site_reference.yaml"
    label="$label ref"
  fi
  t0=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$bin/laflector-tracker" --site "$site" --input "$d/scans.lcmlog" --tracks-csv "$d/tracks_$m.csv" \
    --options "$root/maps/tracker_sim.yaml" --model "$m" --quiet ${TRACKER_ARGS:-} 2> /dev/null
  t1=$(date +%s.%N)
  "$bin/laflector-eval" --gt "$d/gt_tracks.csv" --tracks "$d/tracks_$m.csv" --exclude-unseen --exclude-sitting \
    --json "$d/eval_$m.json" --quiet
  python3 - "$d/eval_$m.json" "$label" "$m" "$t0" "$t1" << 'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["paper"]
fails = "/".join("0" if p[k] else "1" for k in ("positioning_pass", "classification_pass", "identification_pass"))
st = j.get("standing_recall") or {}
standing = ("standing %d min %.3f mean %.3f" % (st["people"], st["min"], st["mean"])
            if st.get("people") else "standing -")
print("%-26s %-8s MOTA %.3f IDF1 %.3f IDSW %3d  %s  tracks %d for %d people  paper pos/cls/id failures %s  track %.1f s"
      % (sys.argv[2], sys.argv[3], j["mota"], j["idf1"], j["id_switches"], standing, p["distinct_tracks"],
         p["distinct_people"], fails, float(sys.argv[5]) - float(sys.argv[4])))
EOF
}

for s in "${scenes[@]}"; do
  if [ "$s" = person_following ]; then
    bag="$data/ros1/person_following_outdoor.bag.zip" labels="$data/labels/person_following_outdoor_gt.csv"
    [ -f "$bag" ] && [ -f "$labels" ] || { echo "tracker_scores: no $bag or $labels" >&2; exit 1; }
    d="$out/person_following"
    mkdir -p "$d"
    printf 'platform: {ego_motion: scan_matching}\nsensors:\n  - name: laser\n    topic: /scan_base2\n' > "$d/site.yaml"
    printf 'detector: %s\n' "${DETECTOR:-trees}" > "$d/detector.yaml"
    t0=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$bin/laflector-tracker" --site "$d/site.yaml" --input "$bag" --tracks-csv "$d/tracks.csv" --platform-poses-csv \
      "$d/poses.csv" --detector-options "$d/detector.yaml" --quiet ${TRACKER_ARGS:-} 2> /dev/null
    t1=$(date +%s.%N)
    "$bin/laflector-eval" --gt-labels "$labels" --tracks "$d/tracks.csv" --platform-poses "$d/poses.csv" \
      --json "$d/eval.json" --quiet
    python3 - "$d/eval.json" "${DETECTOR:-trees}" "$t0" "$t1" << 'EOF2'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["persons"][0]
print("%-26s %-8s followed person in %.1f %% of %d labelled scans, %d identity changes, mean error %.3f m; "
      "%d false tracks in %.0f s (%.1f per minute)  track %.1f s"
      % ("person_following", sys.argv[2], 100.0 * p["matched"] / p["frames"], p["frames"], p["id_switches"],
         j["motp_m"], j["unmatched_tracks"], j["scored_span_s"], 60.0 * j["unmatched_tracks"] / j["scored_span_s"],
         float(sys.argv[4]) - float(sys.argv[3])))
EOF2
    python3 - "$labels" "$d/labels_half1.csv" "$d/labels_half2.csv" << 'EOF3'
import sys
rows = [l for l in open(sys.argv[1]) if l.strip()]
t0 = int(rows[0].split(",")[0])
with open(sys.argv[2], "w") as a, open(sys.argv[3], "w") as b:
    for l in rows:
        (a if int(l.split(",")[0]) - t0 < 360 * 10**9 else b).write(l)
EOF3
    for h in 1 2; do
      "$bin/laflector-eval" --gt-labels "$d/labels_half$h.csv" --tracks "$d/tracks.csv" --platform-poses "$d/poses.csv" \
        --json "$d/eval_half$h.json" --quiet
      python3 - "$d/eval_half$h.json" "$h" << 'EOF4'
import json, sys
j = json.load(open(sys.argv[1]))
p = j["persons"][0]
print("  %s half: %.1f %% of %d labelled scans, %d identity changes, mean error %.3f m, %d false tracks (%.1f per minute)"
      % ("first (development)" if sys.argv[2] == "1" else "second (validation)", 100.0 * p["matched"] / p["frames"],
         p["frames"], p["id_switches"], j["motp_m"], j["unmatched_tracks"], 60.0 * j["unmatched_tracks"] / j["scored_span_s"]))
EOF4
    done
    continue
  fi
  if [ "$s" = trajectories ]; then
    shopt -s nullglob
    files=("$data"/trajectories/*_obsmat.txt)
    shopt -u nullglob
    [ ${#files[@]} -gt 0 ] || { echo "tracker_scores: no $data/trajectories/*_obsmat.txt" >&2; exit 1; }
    for f in "${files[@]}"; do
      name="$(basename "$f" _obsmat.txt)"
      d="$out/traj_${name}_s${seed}"
      [ -f "$d/gt_tracks.csv" ] ||
        "$bin/laflector-sim" --trajectories "$f" --sensors "${SENSORS:-4}" --seed "$seed" --out "$d" > "$d.sim.txt" 2>&1
      for m in ${MODELS:-kalman}; do score "$d" "$name" "$m"; done
    done
    # No one stands through a densest minute of these files; in this stretch of
    # seq_hotel people 361, 369 and 371 stand throughout (standing recall).
    for fw in "eth_seq_hotel:644.84,18.4"; do
      name="${fw%%:*}" window="${fw#*:}"
      f="$data/trajectories/${name}_obsmat.txt"
      [ -f "$f" ] || continue
      d="$out/traj_${name}_w${window/,/_}_s${seed}"
      [ -f "$d/gt_tracks.csv" ] || "$bin/laflector-sim" --trajectories "$f" --window "$window" --sensors "${SENSORS:-4}" \
        --seed "$seed" --out "$d" > "$d.sim.txt" 2>&1
      for m in ${MODELS:-kalman}; do score "$d" "$name@$window" "$m"; done
    done
    continue
  fi
  for run in ${RUNS:-1 2 3 4 5}; do
    d="$out/$s$run"
    [ "$seed" = 0 ] || d="$out/${s}${run}_s$seed"
    # shellcheck disable=SC2086
    [ -f "$d/gt_tracks.csv" ] ||
      "$bin/laflector-sim" --scenario "$s" --run "$run" --seed "$seed" --out "$d" ${SIM_ARGS:-} > /dev/null
    label="$s run $run"
    [ "$seed" = 0 ] || label="$s run $run seed $seed"
    if [ "$s" = robot_empty ]; then  # nobody to score: every confirmed track is false
      for m in ${MODELS:-kalman particle}; do
        # shellcheck disable=SC2086
        "$bin/laflector-tracker" --site "$d/site.yaml" --input "$d/scans.lcmlog" --tracks-csv "$d/tracks_$m.csv" \
          --options "$root/maps/tracker_sim.yaml" --model "$m" --quiet ${TRACKER_ARGS:-} 2> /dev/null
        printf '%-26s %-8s confirmed tracks %d\n' "$label" "$m" "$(tail -n +2 "$d/tracks_$m.csv" | cut -d, -f2 | sort -u | wc -l)"
      done
      continue
    fi
    for m in ${MODELS:-kalman particle}; do score "$d" "$label" "$m"; done
  done
done
