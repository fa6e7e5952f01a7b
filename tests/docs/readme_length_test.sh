#!/usr/bin/env bash
# README.md stays a front page (<= 250 lines) and its first screen states its true length.
set -euo pipefail
f="$1/README.md"
n=$(wc -l < "$f")
[ "$n" -le 250 ] || { echo "README.md has $n lines (at most 250: move reference text into docs/)"; exit 1; }
claim=$(head -12 "$f" | grep -o 'This README is [0-9]* lines' | grep -o '[0-9]*' || true)
[ -n "$claim" ] || { echo "README.md: no 'This README is N lines' in its first 12 lines"; exit 1; }
[ "$claim" = "$n" ] || { echo "README.md says it is $claim lines, it is $n: update the line"; exit 1; }
echo "README.md: $n lines"
