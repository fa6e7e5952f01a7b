#!/usr/bin/env bash
# The docs checker fails on a failing and on a slow block, runs blocks in order in one folder,
# never runs plain blocks, and leaves no temporary folder behind.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
export TMPDIR="$(mktemp -d)"; trap 'rm -rf "$TMPDIR"' EXIT
out="$("$here/run_doc_commands.sh" "$here/fixtures/self_test.md" "$1" "$2")"; rc=$?
echo "$out"
fail() { echo "self-test: $*" >&2; exit 1; }
[ $rc -eq 1 ] || fail "exit status $rc, expected 1"
echo "$out" | grep -q '^self_test.md:9: ok' || fail "first block not ok"
echo "$out" | grep -q '^self_test.md:14: FAILED (exit status 1)' || fail "second block not failed"
echo "$out" | grep -q 'REACHED_2' && fail "a block went on after a failing command"
echo "$out" | grep -q '^self_test.md:20: FAILED (timed out after 1 s)' || fail "slow block not timed out"
if [ -d "$1/../shared/data" ]; then echo "$out" | grep -q '^self_test.md:24: ok' || fail "shared block not ok"
else echo "$out" | grep -q '^self_test.md:24: SKIPPED' || fail "shared block not skipped"; fi
echo "$out" | grep -q '4 runnable blocks' || fail "expected 4 runnable blocks"
[ -z "$(ls -A "$TMPDIR")" ] || fail "left files in TMPDIR: $(ls "$TMPDIR")"
echo "self-test: ok"
