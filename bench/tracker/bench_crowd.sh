#!/usr/bin/env bash
# Crowd throughput of the whole offline job (issue 16): laflector-sim
# --scenario crowd (6 LiDARs, 30 people, 60 s) through laflector-tracker with
# its defaults (warm-up pass over the whole recording, smoothing, CSV and
# summary), process start included.
#   bench/tracker/bench_crowd.sh [RUNS]      # default 3 runs of each
# One core: taskset -c 1 --threads 1, scans/s per second of CPU time (user +
# sys: what other processes cannot inflate). Two cores: taskset -c 0,1
# --threads 2, scans/s per second of wall time (only meaningful on an idle
# machine: the load average is printed).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs="${1:-3}"
bin="$PWD/build/bin"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin/laflector-sim" --scenario crowd --run 1 --out "$tmp/crowd" > /dev/null
run() {  # CPUS THREADS -> "cpu_s wall_s scans"
  /usr/bin/time -f "%U %S %e" -o "$tmp/time" taskset -c "$1" "$bin/laflector-tracker" --site "$tmp/crowd/site.yaml" \
    --input "$tmp/crowd/scans.lcmlog" --tracks-csv "$tmp/t.csv" --summary-json "$tmp/t.json" --threads "$2" --quiet
  local s; s=$(sed -n 's/.*"scans": \([0-9]*\),/\1/p' "$tmp/t.json" | head -1)
  awk -v s="$s" '{ printf "%.2f %.2f %d\n", $1 + $2, $3, s }' "$tmp/time"
}
echo "| run | one core: CPU s | scans/s (CPU) | two cores: wall s | scans/s (wall) | CPU s |"
echo "|---|---|---|---|---|---|"
for i in $(seq "$runs"); do
  read -r c1 w1 n < <(run 1 1)
  read -r c2 w2 n2 < <(run 0,1 2)
  awk -v i="$i" -v c1="$c1" -v w2="$w2" -v c2="$c2" -v n="$n" \
    'BEGIN { printf "| %d | %.2f | %.0f | %.2f | %.0f | %.2f |\n", i, c1, n / c1, w2, n / w2, c2 }'
done
echo "scans per run: $n; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
