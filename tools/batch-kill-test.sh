#!/usr/bin/env bash
# Crash safety, measured: runs a batch, kills it at random moments (SIGINT, SIGTERM or SIGKILL to
# the batch, uniform KILL_MIN_S–KILL_MAX_S, default 2.5–10 s, after each start) KILLS times, resuming it after each kill; checks
# after every kill that no record was lost or changed and every record is whole JSON; then
# resumes to the end and compares the records with an uninterrupted run's (byte for byte except
# wall time). Prints one line per kill and a verdict. Not part of CI (minutes). The delay starts
# at 2.5 s: a SIGINT before the program runs at all (the dynamic loader takes up to ~1.5 s on a
# loaded machine) is dropped by the kernel, since a background job inherits SIGINT as ignored.
#
#   tools/batch-kill-test.sh [BUILD_DIR] [KILLS] [TRIALS]     (default build-release 20 60)
set -euo pipefail
cd "$(dirname "$0")/.."
coop=${1:-build-release}/tools/coop/coop
kills=${2:-20}
trials=${3:-60}
[ -x "$coop" ] || { echo "batch-kill-test: $coop not built" >&2; exit 2; }
tmp=$(mktemp -d /tmp/coop-kill-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
args=(batch scenarios/exp_a.yaml --trials "$trials" -j 2 --timelapse-trials 0 --no-progress)

snapshot() {  # name → "file md5" per record, and fails on a record that is not whole JSON
  local f
  for f in "$tmp"/killed/trials/exp_a/trial_*.json; do
    [ -e "$f" ] || continue
    python3 -c 'import json,sys; json.loads(open(sys.argv[1]).read())' "$f" ||
      { echo "batch-kill-test: FAIL: $f is not a whole record" >&2; exit 1; }
    echo "$(basename "$f") $(md5sum <"$f" | cut -c1-32)"
  done | sort >"$tmp/$1"
}

start=$(date +%s)
"$coop" "${args[@]}" --out "$tmp/reference" >/dev/null 2>&1 || [ $? -eq 1 ]
echo "reference: $trials trials in $(( $(date +%s) - start )) s"
lost=0
: >"$tmp/before"
for k in $(seq "$kills"); do
  sig=$(shuf -n1 -e INT TERM KILL)
  delay=$(python3 -c "import random; print(round(random.uniform(${KILL_MIN_S:-2.5}, ${KILL_MAX_S:-10}), 2))")
  "$coop" "${args[@]}" --out "$tmp/killed" >"$tmp/run_$k.txt" 2>&1 &
  pid=$!
  sleep "$delay"
  kill -"$sig" "$pid" 2>/dev/null || true
  rc=0
  wait "$pid" || rc=$?
  # Workers of a SIGKILLed batch stop on their own (PR_SET_PDEATHSIG): wait for them.
  for i in $(seq 100); do pgrep -f -- "$tmp/killed" >/dev/null || break; sleep 0.1; done
  snapshot after
  gone=$(comm -23 "$tmp/before" "$tmp/after" | wc -l)
  lost=$(( lost + gone ))
  echo "kill $k: SIG$sig after $delay s, exit $rc, $(wc -l <"$tmp/after") records, $gone lost or changed"
  cp "$tmp/after" "$tmp/before"
done
rc=0
"$coop" "${args[@]}" --out "$tmp/killed" >"$tmp/final.txt" 2>&1 || rc=$?
echo "final resume: exit $rc; $(grep -o '[0-9]* of [0-9]* trials already done' "$tmp/final.txt" || echo 'nothing was done yet')"
strip() { sed 's/"wall_time_s":[^,]*,//' "$1"; }
same=no
cmp -s <(strip "$tmp/killed/records.jsonl") <(strip "$tmp/reference/records.jsonl") && same=yes
echo "batch-kill-test: $kills kills, $lost records lost or changed; resumed batch complete: $(wc -l <"$tmp/killed/records.jsonl")/$trials records, equal to the uninterrupted run's (except wall time): $same"
[ "$lost" -eq 0 ] && [ "$same" = yes ]
