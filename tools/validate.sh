#!/usr/bin/env bash
# The validation set (docs/calibration.md, "Validation"): everything the simulator was not tuned
# on. Builds Release and runs Experiment C, C swapped, D, E and both parameter studies at each
# scenario's trial count (the thesis's: C 10, D 15, E 15; the studies as their files say) into
# results-validation/, then prints how long it took.
#
#   tools/validate.sh                          # the scenarios' own seeds
#   tools/validate.sh -- --seed 9001           # extra options for `coop batch` (another seed set,
#                                              # into results-validation-seed9001/)
# Run again, it resumes (finished trials are skipped); after a rebuild it refuses to mix versions
# (add `-- --fresh` to start again).
#
# Environment: COOP_BUILD_DIR (default build-release), COOP_RESULTS (default results-validation),
# COOP_JOBS (default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "validate: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
done

build=${COOP_BUILD_DIR:-build-release}
# Another seed set goes to its own folder: a batch refuses to mix seeds in one (it resumes).
seed_suffix=""
for ((i = 0; i < ${#extra[@]}; i++)); do
  [ "${extra[$i]}" = "--seed" ] && [ $((i + 1)) -lt ${#extra[@]} ] && seed_suffix="-seed${extra[$((i + 1))]}"
done
results=${COOP_RESULTS:-results-validation$seed_suffix}
jobs=${COOP_JOBS:-$(nproc)}

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCOOP_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target coop -j "$jobs"

start=$(date +%s)
"$build/tools/coop/coop" batch scenarios/exp_c.yaml scenarios/exp_c_swapped.yaml \
  scenarios/exp_d.yaml scenarios/exp_e.yaml scenarios/study_dtau20.yaml \
  scenarios/study_dtau40.yaml scenarios/study_t46.yaml scenarios/study_t58.yaml \
  -j "$jobs" --out "$results" --no-progress "${extra[@]}" || rc=$?
echo "validate: took $(( $(date +%s) - start )) s wall; tables in $results/summary.md, report in $results/report.html"
# 1 (some trials timed out: C's do) is a result, not a failure of the script; 2, 3, 130 are.
[ "${rc:-0}" -le 1 ] || exit "$rc"
