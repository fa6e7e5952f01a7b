#!/usr/bin/env bash
# ./laflector fuzz [SECONDS]: builds only the libFuzzer targets (fuzz/fuzz_*.cpp) in build-fuzz/
# with clang, ASan and UBSan, runs each for SECONDS (default 60) on a temporary copy of its seed
# corpus fuzz/corpus/<target>/ (the repository's corpus is never modified) and prints per target
# the executions and the outcome. Exit status 1 when any target crashed, leaked, timed out or ran
# out of memory; the input that did it is kept in build-fuzz/artifacts/<target>/.
# (scripts/setup.sh scripts/packages-fuzz.txt installs clang and its runtimes first.)
# LAFLECTOR_FUZZ_FLAGS adds libFuzzer flags to every run (e.g. -jobs=2, -dict=FILE).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -gt 0 ] || { echo "fuzz: SECONDS must be a positive integer, not '$seconds'" >&2; exit 2; }
jobs="${LAFLECTOR_JOBS:-$(nproc)}"
build=build-fuzz

if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLAFLECTOR_BUILD_FUZZ=ON -DLAFLECTOR_BUILD_APPS=OFF -DLAFLECTOR_BUILD_TESTS=OFF -DLAFLECTOR_BUILD_BENCH=OFF \
    > "$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
  mv "$build.configure.log" "$build/configure.log"
fi
mapfile -t targets < <(cd fuzz && ls fuzz_*.cpp | sed 's/\.cpp$//')
echo "fuzz: building ${targets[*]}"
cmake --build "$build" -j "$jobs" -- "${targets[@]}"

tmp="$(mktemp -d "${TMPDIR:-/tmp}/laflector_fuzz.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
failed=0
printf '%-22s %8s %12s %10s %8s  %s\n' target seconds executions exec/s corpus outcome
for t in "${targets[@]}"; do
  name="${t#fuzz_}"
  corpus="$tmp/corpus/$name"
  rm -rf "$build/artifacts/$name"; mkdir -p "$corpus" "$build/artifacts/$name"
  [ -d "fuzz/corpus/$name" ] && cp -r "fuzz/corpus/$name/." "$corpus/"
  seeds=$(ls "$corpus" | wc -l)
  set +e
  "$build/bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$name/" ${LAFLECTOR_FUZZ_FLAGS:-} "$corpus" > "$tmp/$name.log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$tmp/$name.log" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$tmp/$name.log" | grep -o '[0-9]*$' | tail -1)
  units=$(ls "$corpus" | wc -l)
  if [ $rc -eq 0 ]; then
    outcome="ok (corpus $seeds -> $units inputs)"
  else
    failed=1
    kind=$(grep -o -m1 'ERROR: libFuzzer: [a-z-]*\|ERROR: AddressSanitizer: [a-z-]*\|runtime error\|ERROR: LeakSanitizer' "$tmp/$name.log" || true)
    artifact=$(grep -o "Test unit written to [^ ]*" "$tmp/$name.log" | tail -1 | sed 's/Test unit written to //')
    outcome="FAILED (exit $rc: ${kind:-see log}; input: ${artifact:-none}; log: $build/artifacts/$name/last.log)"
    cp "$tmp/$name.log" "$build/artifacts/$name/last.log"
  fi
  printf '%-22s %8s %12s %10s %8s  %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "$units" "$outcome"
done
[ $failed -eq 0 ] && echo "fuzz: no crash in ${#targets[@]} targets x ${seconds} s" || echo "fuzz: FAILED (inputs kept in $build/artifacts/)"
exit $failed
