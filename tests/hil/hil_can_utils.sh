#!/usr/bin/env bash
# can-utils interoperability on vcan0 (run inside the UML guest by run_in_uml.sh):
#  1. frames written by `cansend` are decoded by bimanual_can_decode (valid and corrupted ones);
#  2. a `candump -l` log of a driver <-> emulator run decodes completely with our tool;
#  3. malformed log lines are reported with their line number.
# Usage: hil_can_utils.sh DECODER EMULATOR HIL_TEST_BINARY
set -euo pipefail
decode=$(readlink -f "$1")
hiltest=$(readlink -f "$3")
fail() { echo "hil_can_utils: FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/hil_can_utils.XXXXXX")
trap 'cd / && rm -rf "$tmp"' EXIT
cd "$tmp"
# A real-time, large-buffer candump: in the guest a default one drops frames under a 1 kHz run.
chrt -f 70 candump -l -r 8388608 vcan0 &
dump=$!
sleep 0.5

kin=$("$decode" --example arm_state_kinematics 5)
hap=$("$decode" --example haptic_state 6 2)
cansend vcan0 "$kin"
cansend vcan0 "$hap"
cansend vcan0 "${kin:0:10}00${kin:12}"   # one payload byte changed: the CRC must reject it
cansend vcan0 7FF#0011223344556677         # a foreign classic frame

BIMANUAL_HIL_SECONDS=2 "$hiltest" --gtest_filter='HilCan.ArmNoFault*'

sleep 0.3
kill -INT "$dump"
wait "$dump" || true
log=$(ls candump-*.log)
lines=$(wc -l < "$log")
echo "hil_can_utils: candump -l wrote $lines frames to $log"

"$decode" --summary "$log" > decoded.txt || fail "decoder failed on the candump log"
head -4 decoded.txt
tail -1 decoded.txt
grep -q "arm_state_kinematics node=1 seq=5 mode=1 q=\[0.100000,-0.785398" decoded.txt ||
  fail "cansend arm_state_kinematics not decoded"
grep -q "haptic_state node=2 seq=6" decoded.txt || fail "cansend haptic_state not decoded"
grep -q "arm_state_kinematics node=1 REJECTED bad_checksum" decoded.txt ||
  fail "corrupted cansend frame not rejected"
grep -q "foreign id=0x7ff len=8" decoded.txt || fail "foreign frame not reported"
summary=$(tail -1 decoded.txt)
get() { sed -n "s/.* $1=\([0-9]*\).*/\1/p" <<< "$summary"; }
cmds=$(get arm_command)
kins=$(get arm_state_kinematics)
dyns=$(get arm_state_dynamics)
[[ -n "$cmds" && "$cmds" -ge 2000 ]] || fail "expected >= 2000 arm_command frames, got '$cmds'"
[[ -n "$kins" && "$kins" -ge 2000 ]] || fail "expected >= 2000 arm_state_kinematics frames, got '$kins'"
[[ "$kins" -eq $((dyns + 1)) ]] ||  # + the one cansend wrote
  fail "kinematics ($kins) should be dynamics ($dyns) + 1"
[[ "$cmds" -eq "$dyns" ]] || fail "every command ($cmds) answered by one state pair ($dyns)"
[[ "$(get arm_state_kinematics_rejected)" == 1 ]] || fail "exactly one rejected frame expected"
[[ "$(get malformed_lines)" == 0 ]] || fail "candump log had malformed lines"

printf '(1700000000.000001) vcan0 111##1ZZ\n(1700000000.000002) vcan0 12#00\n' > bad.log
if "$decode" bad.log 2> bad.err; then fail "malformed log accepted"; fi
grep -q "bad.log:1: malformed candump line" bad.err || fail "line 1 not named"
grep -q "bad.log:2: malformed candump line: identifier '12'" bad.err || fail "line 2 not named"
cat bad.err
echo "hil_can_utils: PASS (commands=$cmds states=$kins+$dyns)"
