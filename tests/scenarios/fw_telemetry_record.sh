#!/bin/sh
# bimanual_fw in real time (1 kHz) with DDS telemetry, and bimanual_record in a separate process:
# the recorder must receive the loop's telemetry at its rate (arm state every cycle, both arms),
# and the firmware's summary must show zero allocations on the loop thread while the publisher
# thread writes to DDS. Run inside tests/support/netns_run.sh.
#   fw_telemetry_record.sh FW RECORD SCENARIO DOMAIN
set -eu
fw=$1 record=$2 scenario=$3 domain=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$record" --domain "$domain" --out "$dir/csv" --duration 6 --topics arm_state,events --quiet &
rec=$!
sleep 1  # discovery on loopback takes tens of ms; the recorder must be up before the loop starts
"$fw" --backend sim --scenario "$scenario" --duration 3 --dds --domain "$domain" \
  --summary "$dir/summary.json" > "$dir/fw.log" 2>&1
wait "$rec"
rows=$(($(wc -l < "$dir/csv/arm_state.csv") - 1))
cycles=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['cycles'])" "$dir/summary.json")
allocs=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['allocations_after_init'])" "$dir/summary.json")
echo "firmware cycles $cycles, arm_state rows received $rows (2 per cycle expected), allocations after init $allocs"
[ "$allocs" -eq 0 ] || { echo "FAIL: the loop thread allocated"; exit 1; }
# Every cycle publishes both arms; allow a few samples lost to discovery at the very start.
[ "$rows" -ge $((2 * cycles - 100)) ] || { echo "FAIL: too few telemetry samples"; cat "$dir/fw.log"; exit 1; }
[ "$rows" -le $((2 * cycles)) ] || { echo "FAIL: more samples than cycles"; exit 1; }
p99_live=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['cycle_time_us']['p99'])" "$dir/summary.json")

# A subscriber that stalls: the recorder is frozen (SIGSTOP) while the loop runs. The loop must
# run every cycle without a fault; its cycle times are printed next to the live run's for
# comparison (a noisy VM: compared, never asserted).
"$record" --domain "$domain" --out "$dir/csv2" --duration 8 --topics arm_state --quiet &
rec=$!
sleep 1
kill -STOP "$rec"
"$fw" --backend sim --scenario "$scenario" --duration 3 --dds --domain "$domain" \
  --summary "$dir/stalled.json" > "$dir/fw2.log" 2>&1
kill -CONT "$rec"
wait "$rec" || true
if /usr/bin/python3 - "$dir/stalled.json" "$p99_live" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("stalled subscriber: cycles %d, faults %s, allocations %d, cycle time p99 %.0f us "
      "(live subscriber: %s us)" % (s["cycles"], s["faults"], s["allocations_after_init"],
                                   s["cycle_time_us"]["p99"], sys.argv[2]))
ok = s["cycles"] == 3000 and not s["faults"] and s["allocations_after_init"] == 0
sys.exit(0 if ok else 1)
PY
then echo "ok"; else echo "FAIL: the loop faulted or allocated with a stalled subscriber"; cat "$dir/fw2.log"; exit 1; fi
