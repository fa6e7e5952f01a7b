#!/usr/bin/env bash
# Runs every ```bash runnable block of one docs page (the convention is in docs/README.md).
#   run_doc_commands.sh PAGE.md REPO_DIR BUILD_DIR
# Each page's blocks run in order, each with bash -euo pipefail and its own time limit, in one
# fresh temporary folder that links the checkout's build/maps/tests/scripts/fuzz/docs (and
# ../shared beside it). Exit 0 when every block passed, 1 when one failed or timed out, 77 when
# every block was skipped (needs ../shared/data, absent).
set -uo pipefail
page="$1"; repo="$(cd "$2" && pwd)"; build="$(cd "$3" && pwd)"
[ -f "$page" ] || { echo "no such page: $page" >&2; exit 1; }
tmp="$(mktemp -d "${TMPDIR:-/tmp}/laflector_docs.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/repo"
ln -s "$build" "$tmp/repo/build"
for d in maps tests scripts fuzz docs; do [ -e "$repo/$d" ] && ln -s "$repo/$d" "$tmp/repo/$d"; done
shared=""
if [ -d "$repo/../shared/data" ]; then shared="$(cd "$repo/../shared" && pwd)"; ln -s "$shared" "$tmp/shared"; fi

# Split the page into blocks: blocks/N.sh plus blocks/N.meta (line, words of the info string).
mkdir -p "$tmp/blocks"
awk -v dir="$tmp/blocks" '
  /^```/ && !inblock { info = substr($0, 4); inblock = 1; runnable = 0
    n = split(info, w, /[ \t]+/)
    if (w[1] == "bash" && w[2] == "runnable") { runnable = 1; k++; start = NR
      meta = ""; for (i = 3; i <= n; i++) meta = meta " " w[i]
      printf "%d%s\n", start, meta > (dir "/" k ".meta"); printf "" > (dir "/" k ".sh") }
    next }
  /^```/ && inblock { inblock = 0; if (runnable) close(dir "/" k ".sh"); next }
  inblock && runnable { print >> (dir "/" k ".sh") }
' "$page"

name="$(basename "$page")"
count=$(ls "$tmp/blocks" | grep -c '\.meta$' || true)
ran=0; skipped=0; failed=0
for i in $(seq 1 "$count"); do
  read -r line words < "$tmp/blocks/$i.meta" || true
  needs_shared=0; limit=120
  for w in $words; do
    case "$w" in
      shared) needs_shared=1 ;;
      timeout=*) limit="${w#timeout=}" ;;
      *) echo "$name:$line: unknown word '$w' in the info string (known: shared, timeout=S)"; failed=$((failed+1)); continue 2 ;;
    esac
  done
  if [ "$needs_shared" = 1 ] && [ -z "$shared" ]; then
    echo "$name:$line: SKIPPED (needs ../shared/data, absent)"; skipped=$((skipped+1)); continue
  fi
  start=$(date +%s%N)
  (cd "$tmp/repo" && timeout --kill-after=10 "$limit" bash -euo pipefail "$tmp/blocks/$i.sh") > "$tmp/out.txt" 2>&1
  rc=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  if [ $rc -eq 0 ]; then
    printf '%s:%s: ok (%d.%01d s)\n' "$name" "$line" $((ms / 1000)) $((ms % 1000 / 100)); ran=$((ran+1))
  else
    [ $rc -eq 124 ] && why="timed out after ${limit} s" || why="exit status $rc"
    echo "$name:$line: FAILED ($why). The block:"; sed 's/^/    /' "$tmp/blocks/$i.sh"
    echo "  its output (last 40 lines):"; tail -n 40 "$tmp/out.txt" | sed 's/^/    /'
    failed=$((failed+1))
  fi
done
echo "$name: $count runnable blocks: $ran passed, $failed failed, $skipped skipped"
[ $failed -gt 0 ] && exit 1
[ $count -gt 0 ] && [ $skipped -eq $count ] && exit 77
exit 0
