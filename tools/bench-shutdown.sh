#!/usr/bin/env bash
# Prints how long coop-robot takes from SIGTERM to exit when kb_frameRead never returns (the
# libkhepera test double's kb_frameRead=hang fault), over N runs: median, min, max. A figure,
# not a test; it fails only if a run does not exit cleanly or does not report the hung camera.
# Usage: tools/bench-shutdown.sh [coop-robot] [runs]   (default build/tools/robot/coop-robot, 20)
# The coop-robot must be built with the test double (a host build with tests on).
# COOP_ROBOT_WRAPPER: run it through this (e.g. qemu-arm-static for an armhf build).
set -euo pipefail
cd "$(dirname "$0")/.."
robot=$(realpath "${1:-build/tools/robot/coop-robot}")
runs=${2:-20}
[ -x "$robot" ] || { echo "bench-shutdown: $robot: not an executable" >&2; exit 1; }
wrapper=${COOP_ROBOT_WRAPPER:-}
tmp=$(mktemp -d /tmp/coop-bench-shutdown.XXXXXX)
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill -TERM "$pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' > "$tmp/lab.key"
cat > "$tmp/bench.robot" <<ROBOT
robot_id: 1
key_file: lab.key
observer_listen: 127.0.0.1:0
peer_listen: 127.0.0.1:0
peers: 127.0.0.1:9
log_file: $tmp/bench.log
ROBOT

times=()
for i in $(seq "$runs"); do
  : > "$tmp/bench.log"
  FAKE_LIBKHEPERA_FAULTS=kb_frameRead=hang $wrapper "$robot" "$tmp/bench.robot" \
    > "$tmp/out.txt" 2>&1 &
  pid=$!
  # Wait until the control loop runs (its first status line), then stop it.
  for _ in $(seq 200); do grep -q " state " "$tmp/bench.log" 2>/dev/null && break; sleep 0.05; done
  t0=$(date +%s%N)
  kill -TERM "$pid"
  rc=0
  wait "$pid" || rc=$?
  t1=$(date +%s%N)
  pid=""
  if [ "$rc" -eq 3 ] && grep -q WATCHDOG "$tmp/bench.log"; then
    # A tick came late on a loaded machine and the watchdog stopped the robot first: not a
    # shutdown to time.
    echo "bench-shutdown: run $i: the watchdog tripped before SIGTERM; not counted" >&2
    continue
  fi
  [ "$rc" -eq 0 ] || { cat "$tmp/out.txt" >&2; echo "bench-shutdown: run $i exited $rc" >&2; exit 1; }
  grep -q "left its thread" "$tmp/bench.log" ||
    { cat "$tmp/bench.log" >&2; echo "bench-shutdown: run $i did not report the hung camera" >&2; exit 1; }
  times+=($(( (t1 - t0) / 1000000 )))
done
[ ${#times[@]} -gt 0 ] || { echo "bench-shutdown: no run counted" >&2; exit 1; }
sorted=($(printf '%s\n' "${times[@]}" | sort -n))
n=${#sorted[@]}
if (( n % 2 )); then median=${sorted[n / 2]}; else median=$(( (sorted[n / 2 - 1] + sorted[n / 2]) / 2 )); fi
echo "bench-shutdown: SIGTERM to exit with a hung camera, $n runs: median ${median} ms," \
  "min ${sorted[0]} ms, max ${sorted[n - 1]} ms"
