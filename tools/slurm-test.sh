#!/usr/bin/env bash
# CI: `coop batch --slurm` on a real single-node Slurm. Starts a private munged, slurmctld and
# slurmd (Debian slurm-wlm, config, state and logs in a temporary folder, loopback only),
# submits a 6-trial Experiment A batch as a job array, waits for it and its merge job, and
# checks that the merged records equal a local `-j 2` run of the same seeds byte for byte
# (except wall time), the traces too. Then removes one record and submits again: only that
# trial may be queued, and the records must match again. Stops every daemon at the end.
#
#   tools/slurm-test.sh [BUILD_DIR]     (default build; needs tools/install-deps.sh's packages)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
coop=$PWD/$build/tools/coop/coop
[ -x "$coop" ] || { echo "slurm-test: $coop not built" >&2; exit 2; }
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null || { echo "slurm-test: $p missing (tools/install-deps.sh)" >&2; exit 2; }
done

tmp=$(mktemp -d /tmp/coop-slurm-test.XXXXXX)
chmod 0755 "$tmp"  # munged wants every folder above its socket searchable by all
export SLURM_CONF=$tmp/etc/slurm.conf
fail() { echo "slurm-test: FAIL: $*" >&2; for f in "$tmp"/log/*.log; do echo "--- $f" >&2; tail -n 20 "$f" >&2; done; exit 1; }

# Stop by pid file; a zombie still answers kill -0, so look at /proc/PID/stat.
alive() { [ -r "/proc/$1/stat" ] && ! grep -q '^[0-9]* ([^)]*) Z' "/proc/$1/stat"; }
stop_pidfile() {
  local f=$1 pid i
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  kill -TERM "$pid" 2>/dev/null || return 0
  for i in $(seq 50); do alive "$pid" || return 0; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
}
cleanup() {
  scancel --quiet --user="$(id -un)" 2>/dev/null || true
  stop_pidfile "$tmp/run/slurmd.pid"
  stop_pidfile "$tmp/run/slurmctld.pid"
  stop_pidfile "$tmp/run/munged.pid"
  # slurmstepd ignores SIGTERM: any left from our jobs (their command line names our folder).
  for pid in $(pgrep -f -- "$tmp" || true); do kill -KILL "$pid" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

mkdir -p "$tmp"/{etc,run,log,state,spool,lib} "$tmp/key"
chmod 0755 "$tmp/run"
chmod 0700 "$tmp/key" "$tmp/lib"
head -c 1024 /dev/urandom >"$tmp/key/munge.key"
chmod 0400 "$tmp/key/munge.key"
munged --socket="$tmp/run/munge.socket.2" --key-file="$tmp/key/munge.key" \
  --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/lib/munge.seed" || fail "munged did not start"

host=$(hostname -s)
# Ports of our own, away from a system Slurm's 6817/6818.
port=$(( 20000 + RANDOM % 20000 ))
mem=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
cpus=$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p')
cat >"$SLURM_CONF" <<CONF
ClusterName=coopci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/run/munge.socket.2
SlurmUser=$(id -un)
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0
MailProg=/bin/true
MinJobAge=600
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$(( mem * 9 / 10 )) State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for i in $(seq 60); do
  sinfo -h -o '%T' 2>/dev/null | grep -qx idle && break
  sleep 0.5
done
sinfo -h -o '%T' | grep -qx idle || fail "the node never became idle: $(sinfo 2>&1)"

args=(batch scenarios/exp_a.yaml --trials 6 --set experiment.time_limit_s=60 --no-progress)
wait_jobs() {  # job ids...; fails after 300 s
  local ids; ids=$(IFS=,; echo "$*")
  for i in $(seq 600); do
    [ -z "$(squeue -h -j "$ids" 2>/dev/null)" ] && return 0
    sleep 0.5
  done
  fail "jobs $ids still queued after 300 s: $(squeue 2>&1)"
}
submit() {  # → "ARRAY MERGE" job ids, the submit output in $tmp/submit.txt
  "$coop" "${args[@]}" --slurm --out "$tmp/slurm" >"$tmp/submit.txt" 2>&1 || fail "submit: $(cat "$tmp/submit.txt")"
  sed -n 's/^submitted array job \([0-9]*\) .* merge job \([0-9]*\)$/\1 \2/p' "$tmp/submit.txt"
}
strip_wall() { sed 's/"wall_time_s":[^,]*,//' "$1"; }
compare() {
  [ "$(wc -l <"$tmp/slurm/records.jsonl")" -eq 6 ] || fail "the merge wrote $(wc -l <"$tmp/slurm/records.jsonl") records, want 6"
  cmp <(strip_wall "$tmp/slurm/records.jsonl") <(strip_wall "$tmp/local/records.jsonl") ||
    fail "merged records differ from the local run's (beyond wall time)"
  for k in 0 1 2 3 4 5; do
    cmp "$tmp/slurm/trials/exp_a/trial_${k}_trace.csv" "$tmp/local/trials/exp_a/trial_${k}_trace.csv" ||
      fail "trial $k's trace differs"
  done
}

start=$(date +%s%N)
read -r array merge < <(submit)
[ -n "${merge:-}" ] || fail "no job ids in: $(cat "$tmp/submit.txt")"
wait_jobs "$array" "$merge"
round_ms=$(( ($(date +%s%N) - start) / 1000000 ))
grep -q "success\|timeout" "$tmp/slurm/records.jsonl" || fail "no records merged"
[ -s "$tmp/slurm/report.html" ] || fail "the merge job wrote no report.html"

local_start=$(date +%s%N)
"$coop" "${args[@]}" -j 2 --out "$tmp/local" >"$tmp/local.txt" 2>&1 || [ $? -eq 1 ] || fail "local batch: $(cat "$tmp/local.txt")"
local_ms=$(( ($(date +%s%N) - local_start) / 1000000 ))
compare

# A re-submit queues only what is missing.
rm "$tmp/slurm/trials/exp_a/trial_3.json"
read -r array2 merge2 < <(submit)
grep -q "5 of 6 trials already done" "$tmp/submit.txt" || fail "resume not reported: $(cat "$tmp/submit.txt")"
grep -q "(1 trials, 1 tasks)" "$tmp/submit.txt" || fail "the re-submit queued more than the missing trial: $(cat "$tmp/submit.txt")"
wait_jobs "$array2" "$merge2"
compare
echo "slurm-test: ok: 6-trial array + merge in $round_ms ms (local -j 2: $local_ms ms); merged records equal the local run's byte for byte except wall time, traces too; a re-submit ran only the missing trial"
