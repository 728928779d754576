#!/usr/bin/env bash
# The README's main command: builds Release and runs experiments A–E headless, leaving the
# tables (summary.md, summary.csv), the per-trial records and the plots in results/.
#
#   tools/run-experiments.sh            # the thesis's trial counts (A 20, B 20, C 10, D 15, E 15):
#                                       # 4–5 min on 2 cores (measured), plus the build
#   tools/run-experiments.sh --quick    # 3 trials per experiment, a smoke run
#   tools/run-experiments.sh --full     # the same as the default
#   COOP_TRIALS=5 tools/run-experiments.sh   # any count per experiment
#   tools/run-experiments.sh -- --set observer.rate_hz=5   # extra options for `coop batch`
#   tools/run-experiments.sh -- --fresh                    # start again after a rebuild
#
# Run again, it resumes: finished trials are skipped. After a rebuild (another version) or with
# other options, `coop batch` refuses to mix them into results/: use -- --fresh or COOP_RESULTS.
#
# Environment: COOP_BUILD_DIR (default build-release), COOP_RESULTS (default results),
# COOP_JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

trials=""
mode=default
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=quick; shift ;;
    --full) mode=full; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "run-experiments: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done
case "$mode" in
  quick) trials="--trials 3" ;;
  full) trials="" ;;                      # each scenario's experiment.trials
  default) trials="" ;;
esac
[ -n "${COOP_TRIALS:-}" ] && trials="--trials $COOP_TRIALS"

build=${COOP_BUILD_DIR:-build-release}
# Another seed set goes to its own folder: a batch refuses to mix seeds in one (it resumes).
seed_suffix=""
for ((i = 0; i < ${#extra[@]}; i++)); do
  [ "${extra[$i]}" = "--seed" ] && [ $((i + 1)) -lt ${#extra[@]} ] && seed_suffix="-seed${extra[$((i + 1))]}"
done
results=${COOP_RESULTS:-results$seed_suffix}
jobs=${COOP_JOBS:-$(nproc)}

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCOOP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target coop -j "$jobs"

start=$(date +%s)
# shellcheck disable=SC2086
"$build/tools/coop/coop" batch scenarios/exp_a.yaml scenarios/exp_b.yaml scenarios/exp_c.yaml \
  scenarios/exp_d.yaml scenarios/exp_e.yaml $trials -j "$jobs" --out "$results" "${extra[@]}" || rc=$?
echo "run-experiments: batch took $(( $(date +%s) - start )) s; tables in $results/summary.md, plots in $results/plots/, report in $results/report.html"
exit "${rc:-0}"  # coop's code: 1 when some trials timed out (README, "Exit codes")
