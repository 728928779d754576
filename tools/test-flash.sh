#!/usr/bin/env bash
# End-to-end test of tools/flash/coop-flash against a real OpenSSH server on 127.0.0.1: a
# throwaway sshd (high port, temporary host key and authorized key) stands in for the robot,
# and the armhf coop-robot (built with the libkhepera test double) runs under qemu-arm-static,
# invoked explicitly (binfmt_misc may not be registered). Checks deploy, start, a running
# robot, SIGTERM → safe-stop order, and the fetched log. Non-interactive, bounded, cleans up.
# Usage: tools/test-flash.sh [armhf-build-dir]   (default build-armhf; built if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=$(realpath -m "${1:-build-armhf}")
start_s=$(date +%s)
qemu=$(command -v qemu-arm-static) || { echo "test-flash: needs qemu-arm-static" >&2; exit 1; }
sshd=$(command -v sshd || echo /usr/sbin/sshd)
[ -x "$sshd" ] || { echo "test-flash: needs openssh-server" >&2; exit 1; }

if [ ! -x "$build/tools/robot/coop-robot" ]; then
  COOP_CROSS_BUILD_ONLY=1 bash tools/cross-test.sh "$build"
else
  cmake --build "$build" --target coop-robot -j "${COOP_JOBS:-2}" >/dev/null
fi

tmp=$(mktemp -d /tmp/coop-test-flash.XXXXXX)
sshd_pid=""
cleanup() {
  if [ -n "$sshd_pid" ]; then kill "$sshd_pid" 2>/dev/null || true; wait "$sshd_pid" 2>/dev/null || true; fi
  # A robot left running by a failed step: stop it by its recorded pid only.
  if [ -f "$tmp/robot-home/coop-robot.pid" ]; then kill -TERM "$(cat "$tmp/robot-home/coop-robot.pid")" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "test-flash: FAIL: $*" >&2; [ -f "$tmp/sshd.log" ] && tail -n 20 "$tmp/sshd.log" >&2; exit 1; }

# A free high port on loopback.
port=""
for p in $(shuf -i 20000-60000 -n 20); do
  if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then port=$p; break; fi
done
[ -n "$port" ] || fail "no free port"

ssh-keygen -q -t ed25519 -N '' -f "$tmp/host_key"
ssh-keygen -q -t ed25519 -N '' -f "$tmp/client_key"
cp "$tmp/client_key.pub" "$tmp/authorized_keys"
chmod 600 "$tmp/authorized_keys"
mkdir -p "$tmp/robot-home"
# sshd running as root wants its privilege-separation folder.
[ "$(id -u)" -ne 0 ] || mkdir -p /run/sshd
cat > "$tmp/sshd_config" <<CONF
Port $port
ListenAddress 127.0.0.1
HostKey $tmp/host_key
AuthorizedKeysFile $tmp/authorized_keys
PubkeyAuthentication yes
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
StrictModes no
UsePAM no
PidFile $tmp/sshd.pid
Subsystem sftp internal-sftp
CONF
"$sshd" -D -e -f "$tmp/sshd_config" 2>"$tmp/sshd.log" &
sshd_pid=$!
ssh_opts=(--port "$port" --user "$(id -un)" --ssh-opt "IdentityFile=$tmp/client_key"
  --ssh-opt StrictHostKeyChecking=no --ssh-opt "UserKnownHostsFile=$tmp/known_hosts"
  --ssh-opt LogLevel=ERROR)
for _ in $(seq 50); do
  ssh -p "$port" -o BatchMode=yes -o ConnectTimeout=2 -o StrictHostKeyChecking=no \
    -o "UserKnownHostsFile=$tmp/known_hosts" -o LogLevel=ERROR -i "$tmp/client_key" \
    "$(id -un)@127.0.0.1" true 2>/dev/null && break
  sleep 0.2
done
kill -0 "$sshd_pid" 2>/dev/null || fail "sshd did not start"

# The robot's files, as a user would write them.
mkdir -p "$tmp/lab/keys"
head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' > "$tmp/lab/keys/lab.key"
cat > "$tmp/lab/robot1.robot" <<ROBOT
# test robot
robot_id: 1
key_file: keys/lab.key
observer_listen: 127.0.0.1:0
peer_listen: 127.0.0.1:0
peers: 127.0.0.1:9
log_file: robot1.log
behavior:
  d1d2_threshold_px: 30
ROBOT

flash=(bash tools/flash/coop-flash "${ssh_opts[@]}" --build-dir "$build" --allow-test-double
  --remote-dir "$tmp/robot-home" --wrapper "$qemu"
  --env "FAKE_LIBKHEPERA_LOG=$tmp/robot-home/libkhepera-calls.txt")

# A test-double binary is refused without --allow-test-double.
if bash tools/flash/coop-flash "${ssh_opts[@]}" --build-dir "$build" --remote-dir "$tmp/robot-home" \
  deploy 127.0.0.1 "$tmp/lab/robot1.robot" >/dev/null 2>&1; then
  fail "a test-double build was deployed without --allow-test-double"
fi

timeout 120 "${flash[@]}" deploy 127.0.0.1 "$tmp/lab/robot1.robot" || fail "deploy"
for f in coop-robot robot1.robot lab.key; do [ -f "$tmp/robot-home/$f" ] || fail "$f not copied"; done
grep -q '^key_file: lab.key$' "$tmp/robot-home/robot1.robot" || fail "key_file not rewritten"
cmp -s "$build/tools/robot/coop-robot" "$tmp/robot-home/coop-robot" || fail "binary differs"

timeout 60 "${flash[@]}" start 127.0.0.1 "$tmp/lab/robot1.robot" || fail "start"
sleep 2
pid=$(cat "$tmp/robot-home/coop-robot.pid")
kill -0 "$pid" 2>/dev/null || fail "coop-robot not running after start"
timeout 60 "${flash[@]}" stop 127.0.0.1 || fail "stop"
# Exited means gone or a zombie (its parent is init, which may reap it late).
state=$(cut -d' ' -f3 "/proc/$pid/stat" 2>/dev/null || true)
[ -z "$state" ] || [ "$state" = Z ] || fail "coop-robot still running after stop"
timeout 60 "${flash[@]}" --log-dir "$tmp/fetched" log 127.0.0.1 "$tmp/lab/robot1.robot" || fail "log"

log=$tmp/fetched/robot1.log
[ -f "$log" ] || fail "log not fetched"
grep -q "start robot 1" "$log" || fail "log has no start line"
grep -q "SEARCH -> STOPPED (observer stale)" "$log" || fail "log has no transition"
grep -q "safe stop (signal)" "$log" || fail "log has no safe stop after SIGTERM"
# The shutdown order seen by libkhepera (the double's call log, written on the "robot").
calls=$tmp/robot-home/libkhepera-calls.txt
[ -f "$calls" ] || fail "no libkhepera call log"
tail -n 6 "$calls" > "$tmp/last6"
printf '%s\n' 'kh4_set_speed(0,0)' 'kh4_SetMode(0)' 'kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)' \
  'kb_captureStop()' 'kb_camera_release()' 'knet_close(1)' > "$tmp/want"
diff "$tmp/want" "$tmp/last6" >&2 || fail "shutdown sequence differs"
ticks=$(grep -c '^kh4_set_speed' "$calls")
[ "$ticks" -gt 10 ] || fail "only $ticks wheel commands: the control loop did not run"

# A camera whose kb_frameRead never returns: stop still succeeds (coop-flash gives it 1.5 s),
# the motors stop first, and the program leaves the blocked read behind.
rm -f "$calls"
timeout 60 "${flash[@]}" --env FAKE_LIBKHEPERA_FAULTS=kb_frameRead=hang \
  start 127.0.0.1 "$tmp/lab/robot1.robot" || fail "start with a hung camera"
sleep 2
t0=$(date +%s%N)
timeout 60 "${flash[@]}" stop 127.0.0.1 || fail "stop with a hung camera"
stop_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
timeout 60 "${flash[@]}" --log-dir "$tmp/fetched2" log 127.0.0.1 "$tmp/lab/robot1.robot" || fail "log 2"
grep -q "left its thread" "$tmp/fetched2/robot1.log" || fail "hung camera not reported in the log"
grep -q "camera stalled" "$tmp/fetched2/robot1.log" || fail "the stalled camera was not logged"
tail -n 5 "$calls" > "$tmp/last5"
printf '%s\n' 'kh4_set_speed(0,0)' 'kh4_SetMode(0)' 'kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)' \
  'kb_captureStop()' 'knet_close(1)' > "$tmp/want5"
diff "$tmp/want5" "$tmp/last5" >&2 || fail "shutdown sequence with a hung camera differs"
echo "test-flash: coop-flash stop with a hung camera returned in $stop_ms ms"
echo "test-flash: passed in $(( $(date +%s) - start_s )) s (sshd on 127.0.0.1:$port, $ticks wheel commands)"
