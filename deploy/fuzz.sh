#!/usr/bin/env bash
# libFuzzer runs of the harnesses under tests/fuzz (issue 11): configures and builds a clang
# build with AddressSanitizer and UBSan (default build-fuzz/), then runs each harness for
# SECONDS (default 600), one after another, and prints executions, exec/s, coverage and any
# crash file. Exits non-zero if a harness crashed, leaked, hung or ran out of memory.
#
#   deploy/fuzz.sh [SECONDS]
#
# Environment: BUILD_DIR (default build-fuzz), HARNESSES (default all three), JOBS (build
# jobs, default 1). The seed corpus is tests/fuzz/corpus/<harness>/ plus the crash inputs in
# tests/fuzz/regressions/<harness>/; what a run adds goes to $BUILD_DIR/fuzz/corpus/<harness>/
# (kept between runs, not committed), crash files to $BUILD_DIR/fuzz/artifacts/<harness>/.
# A crash input, once fixed, belongs in tests/fuzz/regressions/<harness>/ (replayed by ctest).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${BUILD_DIR:-$root/build-fuzz}"
seconds="${1:-600}"
harnesses="${HARNESSES:-mcap_reader_fuzz cdr_decode_fuzz config_loader_fuzz}"

mkdir -p "$build"
CC="${CC:-clang-14}" CXX="${CXX:-clang++-14}" cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARGUS_FUZZ=ON -DARGUS_SANITIZE=address,undefined \
  -DARGUS_BUILD_BENCH=OFF > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
# shellcheck disable=SC2086
cmake --build "$build" -j "${JOBS:-1}" --target $harnesses

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
summary=""
for h in $harnesses; do
  corpus="$build/fuzz/corpus/$h"
  artifacts="$build/fuzz/artifacts/$h/"
  log="$build/fuzz/$h.log"
  mkdir -p "$corpus" "$artifacts"
  seeds=("$root/tests/fuzz/corpus/$h")
  [ -d "$root/tests/fuzz/regressions/$h" ] && seeds+=("$root/tests/fuzz/regressions/$h")
  echo "fuzz: $h for ${seconds}s (log $log)"
  rc=0
  start=$SECONDS
  (cd "$build/fuzz" && "./$h" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
     -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" "${seeds[@]}") > "$log" 2>&1 || rc=$?
  last="$(grep -E '^#[0-9]+' "$log" | grep -E 'cov: ' | tail -1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  cov="$(echo "$last" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')"
  ft="$(echo "$last" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')"
  crash="$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)"
  line="$h: $((SECONDS - start))s executions=${execs:-?} exec/s=${rate:-?} cov=${cov:-?} ft=${ft:-?}"
  if [ "$rc" -ne 0 ]; then
    failed=1
    line="$line CRASH (exit $rc) ${crash:-see $log}"
    grep -E 'ERROR: |SUMMARY: |runtime error|invariant broken|what\(\)' "$log" | head -5 | sed 's/^/    /' || true
  fi
  echo "$line"
  summary+="$line"$'\n'
done
echo
echo "fuzz summary:"
printf '%s' "$summary"
exit "$failed"
