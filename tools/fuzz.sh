#!/usr/bin/env bash
# Builds every libFuzzer target (clang-14, ASan + UBSan, libraries coverage-instrumented) and
# runs each for N seconds on its seed corpus. Fails on any crash, leak, timeout or sanitizer
# report. Usage: tools/fuzz.sh [seconds]   (default $FUZZ_SECONDS or 60)
# fuzz_scenario loads each input and, when it loads, builds the world, steps one simulated second
# and runs the metrics (tests/fuzz/exercise.hpp). The executions of each run are printed
# (stat::number_of_executed_units); docs/faults.md keeps the totals and findings.
# Corpora are copied to a temporary directory: new inputs never land in the source tree.
# Findings are kept in build-fuzz/findings/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-${FUZZ_SECONDS:-60}}
build=${FUZZ_BUILD_DIR:-build-fuzz}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g"

CC=${CC:-clang-14} CXX=${CXX:-clang++-14} cmake -S . -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOOP_BUILD_TESTS=ON -DCOOP_BUILD_FUZZERS=ON \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" >/dev/null
list="$build/fuzz_targets.txt"
[[ -s $list ]] || { echo "fuzz.sh: no fuzz targets in $list" >&2; exit 1; }
mapfile -t names < <(cut -d' ' -f1 "$list")
cmake --build "$build" -j 2 --target "${names[@]}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
findings="$(cd "$build" && pwd)/findings"
mkdir -p "$findings"
status=0
while read -r name exe; do
  corpus="$work/$name/corpus"
  run="$work/$name/run"  # working directory: scenario files for `extends:` to find
  mkdir -p "$corpus" "$run"
  [[ -d tests/fuzz/corpus/$name ]] && cp tests/fuzz/corpus/"$name"/* "$corpus"/
  if [[ $name == fuzz_scenario ]]; then
    cp scenarios/*.yaml "$corpus"/
    cp scenarios/*.yaml "$run"/
  fi
  dict=()
  [[ -f tests/fuzz/$name.dict ]] && dict=(-dict="$root/tests/fuzz/$name.dict")
  echo "== $name: ${seconds} s, $(ls "$corpus" | wc -l) seeds"
  if (cd "$run" && "$exe" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
        -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
        -artifact_prefix="$findings/$name-" 2>"$work/$name/log"); then
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" \
      "$work/$name/log" || true
    echo "== $name: no findings"
  else
    tail -n 60 "$work/$name/log"
    echo "== $name: FAILED (artifacts in $findings)" >&2
    status=1
  fi
done <"$list"
exit $status
