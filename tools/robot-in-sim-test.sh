#!/usr/bin/env bash
# The robot program in the loop, end to end (issue 19): both robots are the armhf-static
# coop-robot, linked with the simulator's libkhepera (COOP_LIBKHEPERA_IMPL=sim), running under
# qemu-arm; `coop run --robots-external` paces the world to the wall clock and serves them.
# A ~35 s push to the goal (scenarios/ci_robot_in_loop.yaml). Checks: success, the link
# counters (Observer points and peer flags accepted, none malformed or with a bad key), every
# robot's safe stop and exit 0, no process left behind, and under 2 minutes of wall time; then
# that robots stop safely and exit when the simulator is killed with SIGKILL.
# Usage: tools/robot-in-sim-test.sh [host-build-dir] [armhf-sim-build-dir]
#        (defaults build, build-armhf-sim; each is configured and built if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
host=$(realpath -m "${1:-build}")
arm=$(realpath -m "${2:-build-armhf-sim}")
jobs=${COOP_JOBS:-2}
qemu=$(command -v qemu-arm-static || command -v qemu-arm || true)
[ -n "$qemu" ] || { echo "robot-in-sim: needs qemu-arm-static (apt-get install qemu-user-static)" >&2; exit 1; }

[ -f "$host/build.ninja" ] || cmake -S . -B "$host" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$host" --target coop -j "$jobs" >/dev/null
[ -f "$arm/build.ninja" ] || cmake -S . -B "$arm" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/armhf-static.cmake" -DCOOP_ROBOT_ONLY=ON \
  -DCOOP_BUILD_TESTS=OFF -DCOOP_WERROR=ON -DCOOP_LIBKHEPERA_IMPL=sim >/dev/null
cmake --build "$arm" --target coop-robot -j "$jobs" >/dev/null
robot=$arm/tools/robot/coop-robot
file "$robot" | grep -q "ARM, EABI5" || { echo "robot-in-sim: $robot is not armhf" >&2; exit 1; }
file "$robot" | grep -q "statically linked" || { echo "robot-in-sim: $robot is not static" >&2; exit 1; }

tmp=$(mktemp -d /tmp/coop-robot-in-sim.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "robot-in-sim: FAIL: $*" >&2; cat "$tmp/run.txt" >&2 || true; exit 1; }

start_ms=$(( $(date +%s%N) / 1000000 ))
rc=0
# SIGINT at 120 s: coop stops its robots and reaps them before it exits (status 130).
# coop runs itself and the robots under SCHED_RR (its default --rt-priority 5, if allowed).
timeout --signal=INT --kill-after=15 120 "$host/tools/coop/coop" run scenarios/ci_robot_in_loop.yaml \
  --robots-external --robot-wrapper "$qemu" --robot-exe "$robot" --out "$tmp" >"$tmp/run.txt" 2>&1 || rc=$?
wall_ms=$(( $(date +%s%N) / 1000000 - start_ms ))
[ "$rc" -eq 0 ] || fail "coop run exited with status $rc"

stem=$tmp/trials/ci_robot_in_loop/trial_0
grep -q '"outcome":"success"' "$stem.json" || fail "the trial did not succeed"
for f in "${stem}_trace.csv" "${stem}_transitions.csv" "${stem}_robots/realtime.json"; do
  [ -s "$f" ] || fail "$f missing"
done
rt=${stem}_robots/realtime.json
# Read as JSON (not by its spacing): a clean shutdown, and on both links of both robots datagrams
# accepted with none malformed or bad-key.
python3 - "$rt" <<'PY' || fail "realtime.json: $(cat "$rt")"
import json, sys
r = json.load(open(sys.argv[1]))
if not r["clean_shutdown"]:
    sys.exit("not every robot stopped safely with status 0")
for robot in r["robots"]:
    for link in ("observer", "peers"):
        c = robot[link]
        if not (c["parsed"] and c["accepted"] > 0 and c["malformed"] == 0 and c["badkey"] == 0):
            sys.exit(f"robot {robot['robot_id']} {link} link counters: {c}")
if len(r["robots"]) != 2:
    sys.exit("want two robots")
PY
# The trial's files are a normal trial's: coop summarize reads them.
"$host/tools/coop/coop" summarize "$tmp" >"$tmp/summarize.txt" 2>&1 || fail "coop summarize: $(cat "$tmp/summarize.txt")"
grep -q '^| ci_robot_in_loop | 1 | 1 |' "$tmp/summary.md" || fail "summary.md does not count the success"
# No orphan: nothing may still run with the trial's folder on its command line (list only).
if pgrep -f -- "$tmp" >/dev/null; then fail "processes left behind: $(pgrep -af -- "$tmp")"; fi
[ "$wall_ms" -lt 120000 ] || fail "took $wall_ms ms wall (limit 120 s)"

# A simulator killed outright still leaves no robot: each robot has PR_SET_PDEATHSIG(SIGTERM)
# and stops safely.
"$host/tools/coop/coop" run scenarios/ci_robot_in_loop.yaml --robots-external \
  --robot-wrapper "$qemu" --robot-exe "$robot" --out "$tmp/killed" >"$tmp/killed.txt" 2>&1 &
sim=$!
logs=$tmp/killed/trials/ci_robot_in_loop/trial_0_robots
# Both robots must be in their loop (stop handlers installed) before the kill: grep -q over two
# files succeeds when either matches, so each log is checked on its own.
running() { grep -qs "observer age" "$logs/robot0.log" && grep -qs "observer age" "$logs/robot1.log"; }
for _ in $(seq 300); do running && break; sleep 0.1; done
running || fail "the robots did not reach their loop within 30 s: $(cat "$tmp/killed.txt")"
kill -KILL "$sim"
wait "$sim" 2>/dev/null || true
for _ in $(seq 50); do pgrep -f -- "$tmp/killed" >/dev/null || break; sleep 0.1; done
if pgrep -f -- "$tmp/killed" >/dev/null; then fail "robots outlived a killed simulator: $(pgrep -af -- "$tmp/killed")"; fi
for r in 0 1; do
  tail -n 1 "$logs/robot$r.log" | grep -q "safe stop (signal)" ||
    fail "robot $r did not stop safely when the simulator was killed; its log ends: $(tail -n 5 "$logs/robot$r.log")"
done

grep -E "pace|robot [0-9]:" "$tmp/run.txt"
echo "robot-in-sim: passed in $((wall_ms / 1000)).$(( (wall_ms % 1000) / 100 )) s wall (two armhf coop-robot under $(basename "$qemu"))"
