#!/usr/bin/env bash
# The guard notices a file created, one changed and one removed, and passes when nothing changed.
set -uo pipefail
g="$(dirname "$0")/shared_listing.sh"
t="$(mktemp -d)"; trap 'rm -rf "$t"' EXIT
mkdir -p "$t/shared/data/ros1"; echo a > "$t/shared/data/ros1/x.bag"; echo b > "$t/shared/data/y.csv"
fail() { echo "self-test: $*"; exit 1; }
"$g" snapshot "$t/shared" "$t/listing" > /dev/null || fail "snapshot failed"
"$g" compare "$t/shared" "$t/listing" > /dev/null || fail "unchanged tree reported as changed"
echo c > "$t/shared/data/ros1/x.bag.tracks.csv"; echo bb > "$t/shared/data/y.csv"; rm "$t/shared/data/ros1/x.bag"
out="$("$g" compare "$t/shared" "$t/listing")"; rc=$?
echo "$out"
[ $rc -eq 1 ] || fail "exit $rc, expected 1"
echo "$out" | grep -q 'created: ./data/ros1/x.bag.tracks.csv' || fail "creation not named"
echo "$out" | grep -q 'removed: ./data/ros1/x.bag' || fail "removal not named"
echo "$out" | grep -q 'changed: ./data/y.csv (size 2 -> 3' || fail "change not named"
echo "self-test: ok"
