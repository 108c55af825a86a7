#!/usr/bin/python3
"""What DDS Security costs (a measurement, not a test): bimanual_fw runs the box-translation
scenario in real time with --dds, publishing at 1 kHz, and bimanual_record (another process)
records arm_state and object_state; once unsecured and once secured (a site made by
toolchain/security.sh: commands encrypted, telemetry signed; the recorder as the observer).
Prints, per run: telemetry latency (the recorder's receive time minus the controller's cycle
stamp, both CLOCK_MONOTONIC: the loop's compute, the publisher thread's queue and DDS) p50, p99,
max; throughput (samples per second received, and lost against the controller's cycle counter);
and the loop's cycle-time p50/p99/max, overruns and allocations from its summary. Runs are
interleaved (--repeat) so that a drift of the machine hits both.
usage: security_cost.py --fw FW --record RECORD --security-sh SH [--seconds S] [--repeat N]
Run it inside tests/support/netns_run.sh (a private network namespace); writes only in its own
temporary directory, removed at the end."""
import argparse, csv, json, os, shutil, subprocess, sys, tempfile

SCENARIO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config",
                        "scenarios", "box_translation.yaml")


def quantile(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))] if v else float("nan")


def run(a, tmp, name, site):
    sec = ["--security", site] if site else []
    out, summary = os.path.join(tmp, name), os.path.join(tmp, name + ".json")
    rec = subprocess.Popen([a.record, "--domain", a.domain, "--out", out, "--duration",
                            str(a.seconds + 6), "--topics", "arm_state,object_state", "--quiet"] +
                           sec, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    fw = subprocess.run([a.fw, "--backend", "sim", "--scenario", SCENARIO, "--dds", "--domain",
                         a.domain, "--duration", str(a.seconds), "--summary", summary] + sec,
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                        timeout=a.seconds + 60)
    rec.wait(timeout=a.seconds + 60)
    lat, cycles = [], {}
    for topic in ("arm_state", "object_state"):
        rows = list(csv.DictReader(open(os.path.join(out, topic + ".csv"))))
        cycles[topic] = rows
        # The first 2 s hold discovery (and, secured, the handshake): steady state only.
        t0 = int(rows[0]["stamp_ns"]) + 2_000_000_000 if rows else 0
        lat += [(int(r["recv_ns"]) - int(r["stamp_ns"])) * 1e-3 for r in rows
                if int(r["stamp_ns"]) >= t0]
    arm = cycles["arm_state"]
    span = (int(arm[-1]["stamp_ns"]) - int(arm[0]["stamp_ns"])) * 1e-9 if len(arm) > 1 else 1.0
    expected = 2 * (int(arm[-1]["cycle"]) - int(arm[0]["cycle"]) + 1) if arm else 0
    s = json.load(open(summary))
    t = s["cycle_time_us"]
    print("%-10s latency p50 %6.1f us, p99 %6.1f us, max %7.1f us; arm_state %6.0f samples/s, "
          "%d lost; loop p50 %5.1f us, p99 %5.1f us, max %7.1f us, overruns %d, allocations %d"
          % (name, quantile(lat, 0.5), quantile(lat, 0.99), max(lat), len(arm) / span,
             expected - len(arm), t["p50"], t["p99"], t["max"], s["overruns"],
             s["allocations_after_init"]), flush=True)
    return quantile(lat, 0.5), quantile(lat, 0.99), t["p99"]


def main():
    ap = argparse.ArgumentParser()
    for k in ["--fw", "--record", "--security-sh"]:
        ap.add_argument(k, required=True)
    ap.add_argument("--seconds", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--domain", default="47")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="security_cost.")
    try:
        site = os.path.join(tmp, "site")
        subprocess.run([a.security_sh, site, "--site", "bench"], check=True,
                       stdout=subprocess.DEVNULL)
        res = {"unsecured": [], "secured": []}
        for i in range(a.repeat):
            res["unsecured"].append(run(a, tmp, "unsecured%d" % i, None))
            res["secured"].append(run(a, tmp, "secured%d" % i, site))
        mean = {k: [sum(x[j] for x in v) / len(v) for j in range(3)] for k, v in res.items()}
        u, s = mean["unsecured"], mean["secured"]
        print("mean over %d: latency p50 %.1f -> %.1f us, p99 %.1f -> %.1f us; loop p99 %.1f -> "
              "%.1f us (%+.1f %%)" % (a.repeat, u[0], s[0], u[1], s[1], u[2], s[2],
                                       100 * (s[2] / u[2] - 1)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
