#!/bin/bash
# Wake-up latency of the firmware's periodic clock (bimanual_latency) side by side with
# cyclictest (Debian rt-tests), on the same machine, in one run, with the same settings: period,
# SCHED_FIFO priority, CPU, mlockall, power management left alone (cyclictest --default-system;
# --pm-qos makes both hold /dev/cpu_dma_latency at 0 instead, cyclictest's own default).
#
#   compare_cyclictest.sh --tool PATH/bimanual_latency [--duration S] [--rounds R]
#                         [--interval US] [--priority P] [--cpu N|none] [--pm-qos] [--check]
#
# The two run one after the other, never together: at the same priority on the same CPU each
# would delay the other's wake-ups (its own timer expiry and wake-up path run just when the
# other's fires), and on different CPUs they would not measure the same CPU; running both also
# doubles the timer load on a 2-core machine. Background load drifts over time, so with
# --rounds R they alternate R times (cyclictest, ours, cyclictest, ours, ...) and every round is
# printed. Both are reported in µs with the same statistics: min, avg, and p50/p99 as the upper
# edge of the 1 µs histogram bin (LatencyHistogram's convention; cyclictest's histogram via -h and
# --json), max.
#
# Timing is compared, never asserted. --check only makes the exit status say whether both tools
# produced numbers in every round (used by the ctest).
set -euo pipefail

tool=""
duration=10
rounds=1
interval=1000
priority=80
cpu=$(($(nproc) - 1))
pm_qos=0
check=0
while [ $# -gt 0 ]; do
  case "$1" in
    --tool) tool=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --interval) interval=$2; shift 2 ;;
    --priority) priority=$2; shift 2 ;;
    --cpu) cpu=$2; shift 2 ;;
    --pm-qos) pm_qos=1; shift ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "compare_cyclictest.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$tool" ] || [ ! -x "$tool" ]; then
  echo "compare_cyclictest.sh: --tool must name the built bimanual_latency (got '$tool')" >&2
  exit 2
fi
if ! command -v cyclictest > /dev/null; then
  echo "compare_cyclictest.sh: cyclictest not found (Debian package rt-tests, toolchain/packages.txt)" >&2
  exit 2
fi
# cyclictest refuses to run without the right to SCHED_FIFO (even with --policy=other), so the
# comparison needs root, CAP_SYS_NICE or an rtprio limit >= the priority.
if ! chrt -f "$priority" true 2> /dev/null; then
  echo "compare_cyclictest.sh: SCHED_FIFO ${priority} is not permitted here (cyclictest needs it):" \
    "run as root or raise the rtprio limit (docs/realtime_setup.md, section 5)" >&2
  exit 2
fi
loops=$(/usr/bin/python3 -c "print(max(1, round($duration * 1e6 / $interval)))")

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

ct_args=(-m -q -p"$priority" -i"$interval" -l "$loops" -h 20000)
our_args=(--loops "$loops" --interval "$interval" --priority "$priority")
if [ "$cpu" != "none" ]; then
  ct_args+=(-a "$cpu")
  our_args+=(--cpu "$cpu")
fi
if [ "$pm_qos" = 1 ]; then
  our_args+=(--dma-latency 0)
else
  ct_args+=(--default-system)
fi

echo "# wake-up latency: period ${interval} µs, SCHED_FIFO ${priority}, cpu ${cpu}, mlockall," \
  "pm-qos $([ "$pm_qos" = 1 ] && echo "cpu_dma_latency=0" || echo untouched)," \
  "${rounds} round(s) of ${loops} cycles each, sequential"
echo "# kernel $(uname -r), $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# cyclictest ${ct_args[*]} --json=FILE"
echo "# $(basename "$tool") ${our_args[*]}"
for r in $(seq 1 "$rounds"); do
  cyclictest "${ct_args[@]}" --json="$work/ct_$r.json" > "$work/ct_$r.txt" 2> "$work/ct_$r.err" ||
    { echo "cyclictest failed:" >&2; cat "$work/ct_$r.err" >&2; }
  "$tool" "${our_args[@]}" > "$work/our_$r.txt" 2> "$work/our_$r.err" ||
    { echo "bimanual_latency failed:" >&2; cat "$work/our_$r.err" >&2; }
  grep -h "warning" "$work/our_$r.err" >&2 || true
done

/usr/bin/python3 - "$work" "$rounds" "$check" <<'EOF'
import json, re, sys

work, rounds, check = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"

def quantile(hist, count, p, overflow_max):
    # LatencyHistogram::quantile: upper edge of the bin holding rank floor(p*(n-1))+1; the max
    # when the rank lies in the overflow (beyond -h).
    rank = int(p * (count - 1)) + 1
    seen = 0
    for us in sorted(hist):
        seen += hist[us]
        if seen >= rank:
            return us + 1
    return overflow_max

def cyclictest(r):
    try:
        t = json.load(open(f"{work}/ct_{r}.json"))["thread"]["0"]
        hist = {int(k): v for k, v in t["histogram"].items()}
        n = int(t["cycles"])
        if n <= 0:
            return None
        mx = int(t["max"])
        return dict(cycles=n, min=int(t["min"]), avg=int(float(t["avg"])),
                    p50=quantile(hist, n, 0.50, mx), p99=quantile(hist, n, 0.99, mx), max=mx)
    except (OSError, ValueError, KeyError, TypeError):
        return None

def ours(r):
    try:
        text = open(f"{work}/our_{r}.txt").read()
    except OSError:
        return None
    m = re.search(r"^T: .*C:\s*(\d+) Min:\s*(\d+) Act:\s*\d+ Avg:\s*(\d+) P50:\s*(\d+) "
                  r"P99:\s*(\d+) Max:\s*(\d+)$", text, re.M)
    if not m or int(m.group(1)) <= 0:
        return None
    keys = ("cycles", "min", "avg", "p50", "p99", "max")
    return dict(zip(keys, map(int, m.groups())))

ok = True
print(f"{'round':<6}{'tool':<18}{'cycles':>8}{'min':>7}{'avg':>7}{'p50':>7}{'p99':>7}{'max':>8}  (µs)")
for r in range(1, rounds + 1):
    for name, row in (("cyclictest", cyclictest(r)), ("bimanual_latency", ours(r))):
        if row is None or any(row[k] is None for k in ("p50", "p99")):
            print(f"{r:<6}{name:<18}  no numbers")
            ok = False
            continue
        print(f"{r:<6}{name:<18}{row['cycles']:>8}{row['min']:>7}{row['avg']:>7}{row['p50']:>7}"
              f"{row['p99']:>7}{row['max']:>8}")
sys.exit(0 if ok or not check else 1)
EOF
