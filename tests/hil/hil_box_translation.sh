#!/usr/bin/env bash
# HIL box translation: the box_translation scenario over CAN FD on vcan0..vcan3 inside the UML
# guest (bimanual_fw --backend can <-> vcan <-> bimanual_can_emulator --plant ode), 60 s of
# 1 kHz cycles, compared with the simulated backend (bimanual_fw --backend sim --fast).
#
#   hil_box_translation.sh FW EMULATOR SCENARIO RUNNER
#
# Asserts (hil_box_translation_check.py): box held, small slip, torque ratio <= 1, shoulder ratio
# and final box position close to the sim backend's, zero state/command frames lost, corrupt,
# duplicated or out of order, every command answered, no fault. A run that latches a
# missing-frame fault although no frame was lost (answers late, not lost: the guest stalled) is
# reported and repeated, at most 3 attempts. BIMANUAL_HIL_BOX_SECONDS overrides the 60 s.
set -euo pipefail

if [[ "${1:-}" == --guest ]]; then
  # Inside the guest (or natively on a kernel with vcan): emulator, then the firmware.
  shift
  fw=$1 emu=$2 scenario=$3 out=$4 seconds=$5
  rm -f "$out/ready"
  # vcan delivers frames in the NET_RX softirq; once that falls back to ksoftirqd (a normal
  # thread) an always-busy SCHED_FIFO loop starves it and answers arrive cycles late. Run it
  # above the loop and the emulator, as an RT-tuned system runs its network softirq threads.
  if [[ -n "${BIMANUAL_IN_UML:-}" ]]; then
    raised=0
    for d in /proc/[0-9]*; do
      if [[ "$(cat "$d/comm" 2>/dev/null)" == ksoftirqd/* ]] && chrt -f -p 95 "${d#/proc/}"; then
        raised=$((raised + 1))
      fi
    done
    echo "hil box: $raised ksoftirqd thread(s) at SCHED_FIFO 95"
  fi
  # The emulator is the devices: it answers at once (SCHED_FIFO 90, above the loop's 80).
  "$emu" --plant ode --scenario "$scenario" --interfaces vcan0,vcan1,vcan2,vcan3 \
    --ready-file "$out/ready" --summary "$out/emu.json" --idle-exit 2 --rt-priority 90 \
    > "$out/emu.out" 2>&1 &
  emu_pid=$!
  for _ in $(seq 300); do [[ -f "$out/ready" ]] && break; sleep 0.1; done
  [[ -f "$out/ready" ]] || { echo "hil box: emulator not ready"; cat "$out/emu.out"; exit 1; }
  # Every cycle of this guest misses its 1 ms deadline (a system call costs ~40 us in UML and the
  # controller makes ~10 clock reads per cycle; see docs/can_protocol.md §9): the missed-deadline
  # fault is disabled here, the stale-state (3 cycles) and driver thresholds stay the defaults.
  start=$(date +%s.%N)
  rc=0
  "$fw" --backend can --scenario "$scenario" --interfaces vcan0,vcan1,vcan2,vcan3 \
    --duration "$seconds" --overrun-cycles 1000000 --summary "$out/can.json" || rc=$?
  end=$(date +%s.%N)
  wait "$emu_pid" || rc=1
  cat "$out/emu.out"
  echo "hil box: firmware exit $rc, $(awk "BEGIN{printf \"%.1f\", $end - $start}") s wall in the guest"
  exit $rc
fi

fw=$1 emu=$2 scenario=$3 runner=$4
here=$(cd "$(dirname "$0")" && pwd)
seconds=${BIMANUAL_HIL_BOX_SECONDS:-60}
work=$(mktemp -d "${TMPDIR:-/tmp}/bimanual-hil-box.XXXXXX")
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"
t0=$(date +%s)
"$fw" --backend sim --fast --scenario "$scenario" --duration "$seconds" \
  --summary "$work/sim.json" > "$work/sim.out"
echo "[hil box] sim backend reference ($seconds s, --fast): $(( $(date +%s) - t0 )) s"
cat "$work/sim.out"
for attempt in 1 2 3; do
  t1=$(date +%s)
  rm -f "$work/can.json" "$work/emu.json"
  rc=0
  "$runner" --timeout 900 -- "$here/hil_box_translation.sh" --guest "$fw" "$emu" "$scenario" \
    "$work" "$seconds" || rc=$?
  echo "[hil box] attempt $attempt: guest run $(( $(date +%s) - t1 )) s, exit $rc"
  verdict=0
  /usr/bin/python3 "$here/hil_box_translation_check.py" "$work/sim.json" "$work/can.json" \
    "$work/emu.json" "$seconds" || verdict=$?
  if [[ $verdict -eq 3 ]]; then
    echo "[hil box] attempt $attempt: guest stall (answers late, none lost); repeating"
    continue
  fi
  echo "[hil box] total $(( $(date +%s) - t0 )) s"
  [[ $rc -eq 0 ]] || { echo "[hil box] guest run failed (exit $rc)"; exit 1; }
  exit $verdict
done
echo "[hil box] a guest stall on every attempt: failing"
exit 1
