#!/usr/bin/python3
"""Delay and loss between the operator station and the robot (tc netem), with the force feedback
in the loop: the station (bimanual_station: the scripted operator's hands on two simulated Sigma.7
handles that the force feedback pushes) in a user-mode Linux guest, whose kernel has netem; the
robot (bimanual_fw, sim backend, real time at 1 kHz, --dds --haptic dds) on the host, in a network
namespace the test makes, joined to the guest by a tap device (tests/hil/run_in_uml.sh --tap).
netem shapes the guest's egress (station -> robot) and, through ifb, its ingress. The robot is on
the host because the guest is one CPU whose every system call is slow: the loop there fell behind
its 1 ms (cycle p50 434 us) and, run at SCHED_FIFO, starved the DDS threads into lost links; the
station's 1 kHz handles are light enough for it.
The right handle moves the held box (bimanual, twist mode): up, sideways, back, then holds, as
tests/firmware/run/closed_loop_test.cpp does with the delay lines of the simulation. Cases, each
way on the link: none; 10 ms; 50 ms; 5 % loss; 50 ms with the feedback designed for the link's
round trip (config/operator.yaml round_trip_delay) and, the contrast, 50 ms without it.
Checks for each case but the contrast, from the run's summary and the station's:
  - the netem delay is there: the station's measured round trip (a state -> the force computed
    from it) is at least twice the delay;
  - the operator's motion crossed the link: the box was lifted by the command, and it ends within
    1 cm of the command, held (not dropped, slip < 5 mm), no fault, still in bimanual mode;
  - the force feedback reached the handles and the loop through the operator's hands is stable:
    the handles come to rest (< 5 mm/s over the last second), as without delay;
and for the contrast that the same check sees the limit cycle (> 50 mm/s): it can fail.
usage: link_netem.py --fw FW --station STATION --config DIR --runner RUN_IN_UML
  (DIR: the project's config/; RUN_IN_UML: tests/hil/run_in_uml.sh). Needs root; fails, never
skips, without. Everything it writes is in one temporary directory, removed at the end; the
namespace goes with it. (Internally: --guest TMP runs the station's part in the guest.)"""
import argparse, json, os, re, shutil, subprocess, sys, tempfile, time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from netns_link import TapLink, dds_config  # noqa: E402  (tests/support: the one copy)
from checks import check, failures  # noqa: E402

DOMAIN = "44"
SCRIPT_S, FW_S = 9.0, 20.0  # the station's script; the firmware's run (discovery comes first)
OPERATOR = """# the right handle moves the held box, then holds (tests/firmware/run/closed_loop_test.cpp)
0.0 pose right 0 0 0 0 0 0
1.0 pose right 0 0 0 0 0 0
1.2 pose right 0 0 0.02 0 0 0
2.2 pose right 0 0 0.02 0 0 0
2.4 pose right 0 0.02 0 0 0 0
3.4 pose right 0 0.02 0 0 0 0
3.6 pose right 0 -0.02 0 0 0 0
4.6 pose right 0 -0.02 0 0 0 0
4.8 pose right 0 0 0 0 0 0
9.0 pose right 0 0 0 0 0 0
0.0 pose left 0 0 0 0 0 0
9.0 pose left 0 0 0 0 0 0
"""
# name, netem each way (delay ms, loss %), the feedback's designed round trip (s), contrast
CASES = [("no impairment", 0, 0, 0.0, False),
         ("10 ms each way", 10, 0, 0.03, False),
         ("50 ms each way", 50, 0, 0.11, False),
         ("5 % loss each way", 0, 5, 0.01, False),
         ("50 ms each way, feedback designed for no delay", 50, 0, 0.0, True)]


def site(config, tmp, round_trip):
    """A copy of the project's configuration whose feedback is designed for `round_trip`, with
    the scenario of this test (box_translation's box and grasp, this operator)."""
    dst = os.path.join(tmp, "config")
    shutil.copytree(config, dst)
    op = os.path.join(dst, "operator.yaml")
    text, n = re.subn(r"round_trip_delay: [0-9.]+", "round_trip_delay: %g" % round_trip,
                      open(op).read())
    if n != 1:
        raise RuntimeError("%s: no round_trip_delay to set" % op)
    open(op, "w").write(text)
    system = os.path.join(dst, "bimanual.yaml")  # the robot stays where the project has it
    robots = os.path.join(os.path.dirname(os.path.abspath(config)), "robots") + "/"
    text = open(system).read().replace("../robots/", robots)
    # The loop on CPU 1, the guest on CPU 0 (main): a real-time computer keeps its loop's core
    # free; here the guest's kernel, run through ptrace, otherwise takes it for ms at a time.
    text, n = re.subn(r"cpu: -1", "cpu: 1", text)
    if n != 1:
        raise RuntimeError("%s: no loop cpu to set" % system)
    open(system, "w").write(text)
    scenarios = os.path.join(dst, "scenarios")
    open(os.path.join(scenarios, "netem.op"), "w").write(OPERATOR)
    text = open(os.path.join(scenarios, "box_translation.yaml")).read()
    text, n = re.subn(r"remote_operator: \S+", "remote_operator: netem.op", text)
    if n != 1:
        raise RuntimeError("box_translation.yaml: no remote_operator to replace")
    path = os.path.join(scenarios, "netem.yaml")
    open(path, "w").write(text)
    return path


def impair(delay_ms, loss):
    """netem on the guest's link both ways: vec0's egress, and its ingress through ifb0."""
    for cmd in ["tc qdisc del dev vec0 root", "tc qdisc del dev vec0 ingress",
                "tc qdisc del dev ifb0 root"]:
        subprocess.run(cmd.split(), capture_output=True)  # the last case's, if any
    if delay_ms == 0 and loss == 0:
        return
    # netem's queue holds 1000 packets by default: 50 ms of 1 kHz states with DDS's own traffic
    # overflow it (tail drop, which is loss nobody asked for).
    netem = ["netem", "limit", "100000"] + (["delay", "%dms" % delay_ms] if delay_ms else []) + \
        (["loss", "%g%%" % loss] if loss else [])
    for cmd in [["ip", "link", "set", "ifb0", "up"],
                ["tc", "qdisc", "add", "dev", "vec0", "root"] + netem,
                ["tc", "qdisc", "add", "dev", "vec0", "handle", "ffff:", "ingress"],
                ["tc", "filter", "add", "dev", "vec0", "parent", "ffff:", "matchall", "action",
                 "mirred", "egress", "redirect", "dev", "ifb0"],
                ["tc", "qdisc", "add", "dev", "ifb0", "root"] + netem]:
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("%s: %s" % (" ".join(cmd), r.stderr.strip()))


def wait_for(path, seconds):
    end = time.monotonic() + seconds
    while not os.path.exists(path):
        if time.monotonic() > end:
            raise RuntimeError("%s did not appear within %.0f s" % (path, seconds))
        time.sleep(0.1)


def guest(a):
    """The station: one bimanual_station per case, with the case's netem on the link."""
    cfg = json.load(open(os.path.join(a.guest, "guest.json")))
    for cmd in [["ip", "addr", "add", cfg["station_ip"] + "/24", "dev", "vec0"],
                ["ip", "link", "set", "vec0", "up"]]:
        subprocess.run(cmd, check=True)
    dds = dds_config(os.path.join(a.guest, "station.xml"), cfg["station_ip"], cfg["robot_ip"])
    for case in cfg["cases"]:
        d = case["dir"]
        try:
            impair(case["delay_ms"], case["loss"])
            open(d + "/impaired", "w").close()
            wait_for(d + "/go", 120)  # the last case's firmware has stopped: a new one runs
            with open(d + "/station.log", "w") as log:
                rc = subprocess.run([
                    a.station, "--scenario", case["scenario"], "--duration", str(SCRIPT_S),
                    "--wait", "30", "--rate", a.rate, "--dds-config", dds, "--domain", DOMAIN,
                    "--summary", d + "/station.json"], stdout=log, stderr=subprocess.STDOUT,
                    timeout=FW_S + 60).returncode
        except Exception as e:
            rc = "%s: %s" % (type(e).__name__, e)
        open(d + "/station.done", "w").write(str(rc))
    return 0


def run_case(a, link, case):
    d = case["dir"]
    wait_for(d + "/impaired", 300)  # the guest boots first (the first case), about 5 s
    with open(d + "/fw.log", "w") as log:
        fw = subprocess.Popen(link.exec([
            a.fw, "--backend", "sim", "--scenario", case["scenario"], "--dds", "--haptic", "dds",
            "--dds-config", dds_config(d + "/robot.xml", link.host_ip, link.guest_ip),
            "--domain", DOMAIN, "--duration", str(FW_S), "--summary", d + "/fw.json",
            # 20 missed deadlines in a row, not 5: this 2-core machine also runs the guest,
            # whose kernel (through ptrace) stalls the host now and then (seen: a latched
            # missed_deadlines fault in 1 run of 6, no link fault); the count is reported.
            "--overrun-cycles", "20"]),
            stdout=log, stderr=subprocess.STDOUT)
        open(d + "/go", "w").close()
        rc = fw.wait(timeout=FW_S + 60)
    wait_for(d + "/station.done", 120)
    st_rc = open(d + "/station.done").read()
    print("      " + open(d + "/station.log").read().strip().replace("\n", "\n      "))
    print("".join("      fw:" + l.split(":", 1)[1] for l in open(d + "/fw.log")
                  if "remote devices:" in l), end="")
    if st_rc != "0" or rc != 0:
        log = [l for l in open(d + "/fw.log") if "ddsi_udp_conn_write" not in l]
        raise RuntimeError("station exit %s, firmware exit %d: %s" % (st_rc, rc, "".join(log[-10:])))
    return json.load(open(d + "/fw.json")), json.load(open(d + "/station.json"))


def report(name, delay_ms, contrast, fw, st):
    speed = 1e3 * max(st["speed_last_s_m_per_s"])
    rt = st["round_trip_ms"]
    lift = fw["final_object_target_position"][2] - fw["initial_object_position"][2]
    error = sum((x - y) ** 2 for x, y in zip(fw["final_object_position"],
                                              fw["final_object_target_position"])) ** 0.5
    print("      round trip p50 %.1f ms p99 %.1f ms; %d feedback samples; handles in the last "
          "second %.1f mm/s; box lifted %.1f mm by the command, ends %.1f mm from it, slip %.1f "
          "mm; faults %s; firmware cycle p99 %.0f us, %d missed deadlines; the station's %.1f s "
          "took %.1f s" % (
              rt["p50"], rt["p99"], st["feedback_received"], speed, 1e3 * lift, 1e3 * error,
              1e3 * fw["max_object_slip"], fw["faults"] or "none", fw["cycle_time_us"]["p99"],
              fw["overruns"],
              st["duration_s"], st["wall_s"]))
    if fw["faults"]:
        print("      the firmware's events: %s" % fw["events"])
    if contrast:
        check(speed > 50.0, "%s: the handles keep oscillating (the check above can fail)" % name)
        return
    check(rt["p50"] >= 2 * delay_ms, "%s: the added delay is in the round trip" % name)
    check(lift > 0.01 and error < 0.01 and not fw["object_dropped"] and
          fw["max_object_slip"] < 0.005 and not fw["faults"] and fw["final_mode"] == "bimanual",
          "%s: the operator's motion crossed the link, the box is held where commanded" % name)
    check(max(st["force_max_N"]) > 0.5 and speed < 5.0,
          "%s: the force feedback reached the handles and they come to rest" % name)


def main():
    ap = argparse.ArgumentParser()
    for k in ["--fw", "--station", "--config", "--runner", "--guest"]:
        ap.add_argument(k)
    ap.add_argument("--rate", default="1000", help="device states per second (bimanual_station)")
    ap.add_argument("--cases", default=",".join(str(i) for i in range(len(CASES))),
                    help="which cases, by index (default all)")
    a = ap.parse_args()
    if a.guest:
        return guest(a)
    if os.geteuid() != 0:
        print("FAIL  needs root to make a network namespace and a tap device (never skips)")
        return 1
    tmp = tempfile.mkdtemp(prefix="link_netem.")
    os.chmod(tmp, 0o755)
    link, boot = None, None
    try:
        link = TapLink()
        cases = []
        for i in [int(c) for c in a.cases.split(",")]:
            name, delay_ms, loss, round_trip, contrast = CASES[i]
            d = os.path.join(tmp, "case%d" % i)
            os.mkdir(d)
            cases.append({"name": name, "delay_ms": delay_ms, "loss": loss, "contrast": contrast,
                          "round_trip": round_trip, "dir": d,
                          "scenario": site(a.config, d, round_trip)})
        json.dump({"robot_ip": link.host_ip, "station_ip": link.guest_ip, "cases": cases},
                  open(tmp + "/guest.json", "w"))
        boot = subprocess.Popen(link.exec([
            "taskset", "-c", "0", a.runner, "--tap", link.tap, "--timeout", "900", "--mem", "1024M", "--",
            sys.executable, os.path.abspath(__file__), "--guest", tmp, "--station", a.station,
            "--rate", a.rate]),
            stdout=open(tmp + "/guest.log", "w"), stderr=subprocess.STDOUT)
        for case in cases:
            print("case: %s (feedback designed for a %.0f ms round trip)" % (
                case["name"], 1e3 * case["round_trip"]), flush=True)
            try:
                report(case["name"], case["delay_ms"], case["contrast"], *run_case(a, link, case))
            except Exception as e:  # say what happened and go on with the next case
                check(False, "%s: the run completed (%s: %s)" % (case["name"], type(e).__name__, e))
        check(boot.wait(timeout=300) == 0, "the guest ran every case and powered off")
    except Exception as e:
        check(False, "the test ran (%s: %s)" % (type(e).__name__, e))
    finally:
        if boot is not None and boot.poll() is None:
            boot.kill()
        if failures and os.path.exists(tmp + "/guest.log"):
            print("".join("      guest: " + l for l in open(tmp + "/guest.log").readlines()[-15:]))
        if link is not None:
            link.close()
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
