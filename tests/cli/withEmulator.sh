#!/usr/bin/env bash
# Runs a command against a rig-emulator started in the background, for the end-to-end tests.
#   withEmulator.sh WORK KILL_AFTER EMULATOR [emulator options] -- COMMAND [options]
# Starts `EMULATOR --port 0 [options]` (stdout/stderr in WORK/emulator.out, .err), waits for its
# "rig-emulator listening on ADDRESS" line, replaces @ADDRESS@ in COMMAND's options by ADDRESS
# and runs COMMAND; exits with COMMAND's exit code (90: the emulator did not start).
# KILL_AFTER = 0: the emulator is stopped with SIGINT after COMMAND (clean shutdown, its summary
# in emulator.err). KILL_AFTER > 0: COMMAND runs in the background and the emulator is killed
# (SIGKILL) KILL_AFTER seconds later; the Unix time just before the kill is written to
# WORK/kill-time. The emulator never outlives this script (trap), nor 120 s if the script itself
# is killed (a guard process).
set -u
work=$1
killAfter=$2
shift 2
emulator=()
while [[ $# -gt 0 && $1 != -- ]]; do
  emulator+=("$1")
  shift
done
shift
mkdir -p "$work"
rm -f "$work/kill-time"

"${emulator[@]}" --port 0 >"$work/emulator.out" 2>"$work/emulator.err" &
emulatorPid=$!
(sleep 120; kill -9 "$emulatorPid" 2>/dev/null) >/dev/null 2>&1 &
guardPid=$!
cleanup() {
  kill -9 "$emulatorPid" 2>/dev/null
  kill "$guardPid" 2>/dev/null
  wait 2>/dev/null
}
trap cleanup EXIT

address=""
for _ in $(seq 200); do
  address=$(sed -n 's/^rig-emulator listening on //p' "$work/emulator.out")
  [[ -n $address ]] && break
  kill -0 "$emulatorPid" 2>/dev/null || break
  sleep 0.025
done
if [[ -z $address ]]; then
  echo "withEmulator.sh: rig-emulator did not start" >&2
  cat "$work/emulator.err" >&2
  exit 90
fi

command=("${@//@ADDRESS@/$address}")
if [[ $killAfter == 0 ]]; then
  "${command[@]}"
  rc=$?
  kill -INT "$emulatorPid" 2>/dev/null
  wait "$emulatorPid" 2>/dev/null
else
  "${command[@]}" &
  commandPid=$!
  sleep "$killAfter"
  date +%s.%N >"$work/kill-time"
  kill -9 "$emulatorPid"
  wait "$commandPid"
  rc=$?
fi
exit $rc
