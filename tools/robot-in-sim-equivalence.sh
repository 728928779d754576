#!/usr/bin/env bash
# Equivalence of the robot programs in the loop (issue 19): N trials of a scenario with the
# robots as coop-robot processes (coop run --robots-external, the world paced to the wall clock)
# against the same N trials in process (same seeds, so the same placements and floors), then
# both summaries. Takes about N × the scenario's simulated time of wall time (Exp A: ≈ 140 s a
# trial); JOBS paced trials run at once (default 2).
# Usage: tools/robot-in-sim-equivalence.sh [SCENARIO] [N] [OUT]
#   (defaults scenarios/exp_a.yaml, 10, results/robot-in-sim); host builds: build (the
#   simulator) and build-robot-sim (coop-robot with -DCOOP_LIBKHEPERA_IMPL=sim), built if needed.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/exp_a.yaml}
n=${2:-10}
out=${3:-results/robot-in-sim}
jobs=${JOBS:-2}
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build --target coop -j 2 >/dev/null
[ -f build-robot-sim/build.ninja ] || cmake -S . -B build-robot-sim -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCOOP_ROBOT_ONLY=ON -DCOOP_BUILD_TESTS=OFF \
  -DCOOP_LIBKHEPERA_IMPL=sim >/dev/null
cmake --build build-robot-sim --target coop-robot -j 2 >/dev/null
mkdir -p "$out"

build/tools/coop/coop batch "$scenario" --trials "$n" -j 1 --out "$out/in-process" \
  --no-progress --timelapse-trials 0 >/dev/null
failed=0
run_chain() {  # trials $1, $1 + jobs, ...
  for ((k = $1; k < n; k += jobs)); do
    build/tools/coop/coop run "$scenario" --trial "$k" --robots-external \
      --robot-exe build-robot-sim/tools/robot/coop-robot --out "$out/external" \
      >"$out/external_trial_$k.txt" 2>&1 || echo "trial $k: exit $?" >>"$out/external_failures.txt"
  done
}
rm -f "$out/external_failures.txt"
for ((j = 0; j < jobs; ++j)); do run_chain "$j" & done
wait
build/tools/coop/coop summarize "$out/external" >/dev/null
echo "== in process ($n trials)"; sed -n '/^| |/,/^$/p' "$out/in-process/summary.md" | head -4
echo "== robots external ($n trials)"; sed -n '/^| |/,/^$/p' "$out/external/summary.md" | head -4
grep -h "success rate" -A2 "$out/in-process/summary.md" "$out/external/summary.md" | grep -v "^|---"
grep -h "pace" "$out"/external_trial_*.txt
[ ! -f "$out/external_failures.txt" ] || { cat "$out/external_failures.txt"; failed=1; }
exit $failed
