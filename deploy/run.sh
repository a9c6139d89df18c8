#!/usr/bin/env bash
# The quick start: set up, build, and run the demo or the tests.
#
#   deploy/run.sh demo    the UAV mission: take off, fly through the city on optical flow, land
#                         at the goal; prints the summary and where the recording and picture are
#   deploy/run.sh test    every unit and integration test (what CI runs); more arguments go to
#                         ctest (-R NAME ...)
#   deploy/run.sh build   set up and build only
# Arguments after `demo` go to argus launch, e.g. --arg nav=--goal-name=wide_straight.
# Environment: BUILD_DIR (default build), BUILD_TYPE (default RelWithDebInfo),
# ARGUS_SANITIZE (e.g. address,undefined), ARGUS_DOMAIN (demo domain; the manifest says 44).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmd="${1:-}"
shift || true

usage() {
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}

setup_and_build() {
  "$here/setup.sh"
  mkdir -p "$build"
  cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" \
    -DARGUS_SANITIZE="${ARGUS_SANITIZE:-}" > "$build/configure.log" 2>&1 \
    || { cat "$build/configure.log"; exit 1; }
  echo "build: compiling into $build (a first build takes a few minutes)"
  cmake --build "$build" -j 2
}

case "$cmd" in
  build)
    setup_and_build
    ;;
  test)
    setup_and_build
    timeout=300
    if [ -n "${ARGUS_SANITIZE:-}" ]; then
      # Fast DDS 2.9 itself deletes its RTPSReader through a base of another size
      # (new-delete-type-mismatch inside libfastrtps, not in argus): that check is off, every
      # other AddressSanitizer check (leaks included) stays on. UB stops the test.
      export ASAN_OPTIONS="${ASAN_OPTIONS:-new_delete_type_mismatch=0}"
      export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
      # Leaks and races inside third-party libraries, each explained in its file.
      export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp}"
      export TSAN_OPTIONS="${TSAN_OPTIONS:-suppressions=$root/tests/sanitizer/tsan.supp:second_deadlock_stack=1:history_size=4}"
      timeout=900  # instrumented processes are several times slower
      # Under TSan a lockstep mission (every service instrumented) took 450 s alone and passed
      # 900 s with two at once on two cores.
      case "$ARGUS_SANITIZE" in *thread*) timeout=1800 ;; esac
    fi
    # The official MCAP reader for the recording tests (versions pinned in package-lock.json).
    if [ ! -d "$root/tests/mcap_check/node_modules/@mcap/core" ]; then
      (cd "$root/tests/mcap_check" && npm ci --no-audit --no-fund --loglevel=error)
    fi
    cd "$build"
    ctest --output-on-failure -j 2 --timeout "$timeout" "$@"
    ;;
  demo)
    setup_and_build
    # The uav_mission scenario (deploy/uav_mission/launch.pbtxt): argus-dynamics flies the
    # quadrotor in the synthetic city in lockstep, argus-camera renders its forward camera,
    # argus-nav steers on optical flow alone (seed 002), argus-record keeps the run. Then the
    # report: summary and the path over the city map.
    runs="$build/runs"
    mkdir -p "$runs"
    "$build/bin/argus" launch "$here/uav_mission/launch.pbtxt" --run-root "$runs" \
      ${ARGUS_DOMAIN:+--domain "$ARGUS_DOMAIN"} "$@"
    # Run folders are named uav_mission-<date>-<time>: the last in order is this run's.
    run="$(ls -1d "$runs"/uav_mission-* 2>/dev/null | sort | tail -1 || true)"
    if [ -z "$run" ] || [ ! -f "$run/uav_mission.mcap" ]; then
      echo "demo: no recording found under $runs" >&2
      exit 1
    fi
    echo
    "$build/bin/argus" report mission "$run/uav_mission.mcap" -o "$run/mission.png"
    echo "recording: $run/uav_mission.mcap"
    echo "logs:      $run/"
    ;;
  *)
    usage
    ;;
esac
