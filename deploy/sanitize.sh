#!/usr/bin/env bash
# The whole test suite under sanitizers, each in a build folder of its own.
#
#   deploy/sanitize.sh asan    AddressSanitizer + UndefinedBehaviorSanitizer (Debug, build-asan)
#   deploy/sanitize.sh tsan    ThreadSanitizer (RelWithDebInfo, build-tsan)
#   deploy/sanitize.sh all     both, one after the other
# Any report fails the test it happens in (UB halts; ASan, LSan and TSan exit non-zero).
# Suppressions, each explained: tests/sanitizer/lsan.supp and tests/sanitizer/tsan.supp
# (third-party code only). Extra arguments go to ctest, e.g. -R fault_integration_test.
# Expect 3-6x the plain run's time on two cores.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
mode="${1:-}"
shift || true

run_mode() {
  case "$1" in
    asan)
      BUILD_DIR="${ASAN_BUILD_DIR:-$root/build-asan}" BUILD_TYPE=Debug ARGUS_SANITIZE=address,undefined \
        "$here/run.sh" test "${@:2}"
      ;;
    tsan)
      BUILD_DIR="${TSAN_BUILD_DIR:-$root/build-tsan}" BUILD_TYPE=RelWithDebInfo ARGUS_SANITIZE=thread \
        "$here/run.sh" test "${@:2}"
      ;;
    *)
      sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
      exit 2
      ;;
  esac
}

case "$mode" in
  all)
    run_mode asan "$@"
    run_mode tsan "$@"
    ;;
  *)
    run_mode "$mode" "$@"
    ;;
esac
