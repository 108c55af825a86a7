#!/usr/bin/env bash
# bimanual_can_decode on a hand-made candump -l log: every message kind decodes, a damaged frame
# is reported rejected, classic/foreign/error frames are named, malformed lines name their line.
set -euo pipefail
decode=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "decode_tool_test: FAIL: $*" >&2; exit 1; }
t=1700000000
n=0
for kind in arm_command arm_state_kinematics arm_state_dynamics haptic_command haptic_state; do
  n=$((n + 1))
  echo "($t.00000$n) can0 $("$decode" --example $kind $((n * 100)) 2)" >> "$tmp/ok.log"
done
good=$("$decode" --example arm_state_dynamics 9 1)
echo "($t.100000) can1 ${good:0:20}FF${good:22}" >> "$tmp/ok.log"   # damaged payload byte
echo "($t.200000) can1 7FF#DEADBEEF" >> "$tmp/ok.log"                  # foreign classic frame
echo "($t.300000) can1 20000040#0000000000000000" >> "$tmp/ok.log"     # bus-off error frame
echo "($t.400000) can1 111##1DEAD" >> "$tmp/ok.log"                    # short FD frame of ours
"$decode" --summary "$tmp/ok.log" > "$tmp/out.txt" || fail "valid log rejected"
cat "$tmp/out.txt"
grep -q "arm_command node=2 seq=100 mode=1 tau=\[1.5000,-2.2500" "$tmp/out.txt" || fail arm_command
grep -q "arm_state_kinematics node=2 seq=200" "$tmp/out.txt" || fail kinematics
grep -q "arm_state_dynamics node=2 seq=300 mode=1 cmd_echo=300" "$tmp/out.txt" || fail dynamics
grep -q "haptic_command node=2 seq=400 mode=1 grip=2.50000 force=\[1.00000,-2.00000,3.00000\]" "$tmp/out.txt" || fail haptic_command
grep -q "haptic_state node=2 seq=500" "$tmp/out.txt" || fail haptic_state
grep -q "arm_state_dynamics node=1 REJECTED bad_checksum" "$tmp/out.txt" || fail "damaged frame"
grep -q "foreign id=0x7ff len=4" "$tmp/out.txt" || fail foreign
grep -q "error_frame class=0x00000040 (bus-off)" "$tmp/out.txt" || fail "error frame"
grep -q "arm_state_kinematics node=1 REJECTED bad_length" "$tmp/out.txt" || fail "short frame"
grep -q "malformed_lines=0" "$tmp/out.txt" || fail "summary"

printf '%s\n' "($t.1) can0 101##1$(printf '0%.0s' {1..127})" "garbage" "($t.2) can0 1234#00" \
  "($t.3) can0 101#001122334455667788" "($t.4) can0 101##1ABC" "($t) can0" > "$tmp/bad.log"
if "$decode" "$tmp/bad.log" > /dev/null 2> "$tmp/err.txt"; then fail "malformed log accepted"; fi
cat "$tmp/err.txt"
grep -q "bad.log:1: malformed candump line: data has an odd number of hex digits" "$tmp/err.txt" || fail l1
grep -q "bad.log:2: malformed candump line: expected '(' time stamp" "$tmp/err.txt" || fail l2
grep -q "bad.log:3: malformed candump line: identifier '1234' is not 3 or 8 hex digits" "$tmp/err.txt" || fail l3
grep -q "bad.log:4: malformed candump line: data has 9 bytes, more than 8" "$tmp/err.txt" || fail l4
grep -q "bad.log:5: malformed candump line: data has an odd number" "$tmp/err.txt" || fail l5
grep -q "bad.log:6: malformed candump line: missing interface name or frame" "$tmp/err.txt" || fail l6
echo "decode_tool_test: PASS"
