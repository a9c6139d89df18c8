#!/usr/bin/env bash
# Soak run (issue 11): runs a scenario with `argus launch` for MINUTES, samples every process'
# resident memory and open file descriptors every SAMPLE_S seconds from /proc, then stops it and
# prints per process: RSS after the warm-up and at the end, the growth in %, the fd count range,
# and the recorder's stored/lost counts of every topic (argus bag info).
#
#   deploy/soak.sh MINUTES MANIFEST [argus launch arguments...]
#   deploy/soak.sh 30 deploy/surveillance_vtest/launch.pbtxt --arg camera_vtest=--set --arg camera_vtest=loop=true
#
# Environment: BUILD_DIR (default build), SAMPLE_S (default 10), WARMUP_S (default 60: the
# reference RSS is the first sample after it), RUN_ROOT (default /tmp/argus-soak).
# Exit status: 0 if every process ran to the end with RSS growth < 10 % and a constant fd
# count, 1 otherwise (the table says which).
set -euo pipefail
minutes="${1:-}"
manifest="${2:-}"
if [ -z "$minutes" ] || [ -z "$manifest" ]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
[[ "$minutes" =~ ^[0-9]+$ ]] || { echo "soak: MINUTES must be a whole number, not '$minutes'" >&2; exit 2; }
shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${BUILD_DIR:-$here/../build}"
sample_s="${SAMPLE_S:-10}"
warmup_s="${WARMUP_S:-60}"
run_root="${RUN_ROOT:-/tmp/argus-soak}"
mkdir -p "$run_root"
out="$(mktemp -d)"
launcher=""
trap '{ [ -n "$launcher" ] && kill -INT "$launcher" 2> /dev/null; } || true; rm -rf "$out"' EXIT

"$build/bin/argus" launch "$manifest" --run-root "$run_root" "$@" > "$out/launch.log" 2>&1 &
launcher=$!
end=$((SECONDS + minutes * 60))
echo "soak: $manifest for $minutes min (sampling every ${sample_s}s; launcher pid $launcher)"
start=$SECONDS
while [ $SECONDS -lt $end ] && kill -0 "$launcher" 2> /dev/null; do
  sleep "$sample_s"
  t=$((SECONDS - start))
  # "started NAME (pid N)" lines name the processes; the last pid of a name is the live one.
  grep -o 'started [^ ]* (pid [0-9]*)' "$out/launch.log" | sed 's/started \([^ ]*\) (pid \([0-9]*\))/\1 \2/' \
    | awk '{pid[$1]=$2} END {for (n in pid) print n, pid[n]}' | while read -r name pid; do
      [ -d "/proc/$pid" ] || { echo "$t $name dead 0 0" >> "$out/samples"; continue; }
      rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2> /dev/null || echo 0)
      fds=$(ls "/proc/$pid/fd" 2> /dev/null | wc -l)
      echo "$t $name $pid $rss $fds" >> "$out/samples"
    done
  printf '\rsoak: %d of %d s' "$t" $((minutes * 60))
done
echo
alive=1
kill -0 "$launcher" 2> /dev/null || alive=0
kill -INT "$launcher" 2> /dev/null || true
wait "$launcher" || true
if [ "$alive" = 0 ]; then
  echo "soak: the run ended before its time:"
  tail -20 "$out/launch.log"
fi

ok=$alive
printf '%-16s %12s %12s %8s %10s\n' process "rss_warm_kB" "rss_end_kB" "growth" "fds"
for name in $(awk '{print $2}' "$out/samples" | sort -u); do
  awk -v n="$name" -v w="$warmup_s" '
    $2 == n && $3 == "dead" { dead = 1 }
    $2 == n && $3 != "dead" {
      if (ref == "" && $1 >= w) ref = $4
      last = $4
      if (fmin == "" || $5 < fmin) fmin = $5
      if ($5 > fmax) fmax = $5
    }
    END {
      if (ref == "") ref = last
      g = ref > 0 ? 100.0 * (last - ref) / ref : 0
      printf "%-16s %12d %12d %7.1f%% %5d-%-4d%s\n", n, ref, last, g, fmin, fmax, dead ? " (died)" : ""
      exit (dead || g >= 10 || fmin != fmax) ? 1 : 0
    }' "$out/samples" || ok=0
done
for f in $(grep -o 'run folder [^ ]*' "$out/launch.log" | head -1 | sed 's/run folder //'); do
  for m in "$f"/*.mcap; do
    [ -f "$m" ] && "$build/bin/argus" bag info "$m" | sed 's/^/  /'
  done
done
[ "$ok" = 1 ] && echo "soak: PASS" || echo "soak: FAIL"
[ "$ok" = 1 ]
