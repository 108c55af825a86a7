#!/usr/bin/python3
"""A cut between the operator station and the robot while the object is held (the remote devices'
link, firmware/remote): two network namespaces joined by a veth pair, the robot (bimanual_fw, sim
backend, real time, --dds --haptic dds, and bimanual_record) in one, the station (bimanual_console
and a driver that is its page: it pushes the right handle in twist mode at 60 Hz) in the other;
DDS crosses the link by unicast. The robot side's end of the pair goes down for 3 s, then up.
Checks, from the controller's telemetry (object_state.csv, recorded on the robot's side):
  - before the cut the handle moves the object command;
  - the command stops within 100 ms of the last state that crossed the link (the controller's
    max_age) and nothing moves on stale input while the link is down;
  - the object is not dropped (the run's summary) and the arms hold it where it was;
  - after the link returns nothing moves until the operator presses and releases the clutch;
    then the command moves again.
usage: link_partition.py --fw FW --console CONSOLE --record RECORD --scenario FILE
Needs root (network namespaces); fails, never skips, without. Everything it writes is in one
temporary directory, removed at the end, and the namespaces go with it.
(Internally: --driver URL runs the page's part inside the station's namespace.)"""
import argparse, csv, json, math, os, shutil, subprocess, sys, tempfile, time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from console_url import read_url, ws_url  # noqa: E402  (tests/support: the one copy)
from netns_link import Link  # noqa: E402
from checks import check, failures  # noqa: E402

DOMAIN = "43"
CUT_AT, JOIN_AT, PRESS_AT, RELEASE_AT, RUN_FOR = 4.0, 7.0, 10.0, 10.4, 14.0  # s after the start


def rotate_back(q, v):
    """R(q)^T v for a unit quaternion q = [w, x, y, z]."""
    w, x, y, z = q
    x, y, z = -x, -y, -z
    t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])]
    return [v[0] + w * t[0] + (y * t[2] - z * t[1]), v[1] + w * t[1] + (z * t[0] - x * t[2]),
            v[2] + w * t[2] + (x * t[1] - y * t[0])]


def driver(url):
    """The page's part: control, then both handles at 60 Hz, the right one 5 mm along +x of W
    (twist mode: a steady push), the clutch pressed and released on the schedule."""
    import websocket  # Debian python3-websocket
    ws = websocket.create_connection(ws_url(url), timeout=5)
    scene = json.loads(ws.recv())
    ws.send(json.dumps({"op": "control"}))
    mapping = scene["devices"]["mapping"]
    start = time.monotonic()
    print("START %.6f" % start, flush=True)
    ws.settimeout(0.001)
    while time.monotonic() - start < RUN_FOR:
        t = time.monotonic() - start
        for h, hand in enumerate(["left", "right"]):
            nominal = mapping[h]["nominal_D"]
            push = rotate_back(mapping[h]["R_W_D"], [0.005, 0.0, 0.0]) if h == 1 else [0, 0, 0]
            ws.send(json.dumps({"op": "device", "hand": hand,
                                "position": [nominal[i] + push[i] for i in range(3)],
                                "orientation": nominal[3:], "velocity": [0, 0, 0],
                                "angular_velocity": [0, 0, 0],
                                "clutch": PRESS_AT <= t < RELEASE_AT}))
        try:
            while True:
                ws.recv()  # frames and refusals: not needed here
        except Exception:
            pass
        time.sleep(1 / 60)
    ws.close()
    return 0


def commands(path):
    rows = []
    for r in csv.DictReader(open(path)):
        p = lambda k: [float(r[k + c]) for c in "xyz"]
        rows.append((int(r["stamp_ns"]) * 1e-9, p("p_cmd_"), p("p_meas_")))
    return rows


def between(rows, t0, t1):
    return [r for r in rows if t0 <= r[0] <= t1]


def spread(rows, i=1):
    """The largest distance of a pose in rows from the first one [m]."""
    return max((math.dist(r[i], rows[0][i]) for r in rows), default=0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver")
    for k in ["--fw", "--console", "--record", "--scenario"]:
        ap.add_argument(k)
    a = ap.parse_args()
    if a.driver:
        return driver(a.driver)
    if os.geteuid() != 0:
        print("FAIL  needs root to make network namespaces (this test never skips)")
        return 1
    tmp = tempfile.mkdtemp(prefix="link_partition.")
    link, procs = None, []
    try:
        link = Link()
        robot_cfg = link.dds_config(link.robot, os.path.join(tmp, "robot.xml"))
        station_cfg = link.dds_config(link.station, os.path.join(tmp, "station.xml"))
        dds = ["--domain", DOMAIN]
        procs.append(subprocess.Popen(link.exec(link.robot, [
            a.record] + dds + ["--dds-config", robot_cfg, "--out", tmp + "/csv", "--duration",
                               "26", "--topics", "object_state", "--quiet"])))
        procs.append(subprocess.Popen(link.exec(link.robot, [
            a.fw, "--backend", "sim", "--scenario", a.scenario, "--dds", "--haptic", "dds",
            "--dds-config", robot_cfg, "--duration", "24", "--summary", tmp + "/summary.json"] +
            dds), stdout=open(tmp + "/fw.log", "w"), stderr=subprocess.STDOUT))
        con = subprocess.Popen(link.exec(link.station, [
            a.console, "--scenario", a.scenario, "--dds-config", station_cfg, "--port", "0",
            "--duration", "26"] + dds), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            text=True)
        procs.append(con)
        m = read_url(con)
        if not m:
            raise RuntimeError("the console printed no URL")
        url = m.group(0)
        time.sleep(3.0)  # discovery across the link; the scenario holds the box in bimanual mode
        drv = subprocess.Popen(link.exec(link.station, [sys.executable, os.path.abspath(__file__),
                                                        "--driver", url]),
                               stdout=subprocess.PIPE, text=True)
        procs.append(drv)
        start = float(drv.stdout.readline().split()[1])
        time.sleep(max(0.0, start + CUT_AT - time.monotonic()))
        link.set_up(False)
        cut = time.monotonic()
        time.sleep(max(0.0, start + JOIN_AT - time.monotonic()))
        link.set_up(True)
        join = time.monotonic()
        print("      the link was down %.3f s (from %.3f s after the driver's start)"
              % (join - cut, cut - start))
        for p in procs:
            p.wait(timeout=60)
        rows = commands(tmp + "/csv/object_state.csv")
        summary = json.load(open(tmp + "/summary.json"))
        report(rows, start, cut, join, summary)
    except Exception as e:  # say what happened, with the firmware's last words
        check(False, "the run completed (%s: %s)" % (type(e).__name__, e))
        if os.path.exists(tmp + "/fw.log"):
            lines = [l for l in open(tmp + "/fw.log") if "ddsi_udp_conn_write" not in l]
            print("".join("      fw: " + l for l in lines[-15:]))
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
        if link is not None:
            link.close()
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failures" % len(failures))
    return 1 if failures else 0


def report(rows, start, cut, join, summary):
    before = between(rows, start + 1.0, cut)
    moved = math.dist(before[-1][1], before[0][1]) if before else 0.0
    print("      before the cut the command moved %.1f mm in %.1f s"
          % (1000 * moved, cut - start - 1.0))
    check(moved > 0.005, "the station's handle moves the object command before the cut")
    down = between(rows, cut, join)
    # The last sample whose command still changed: when the controller stopped using input.
    last_change = cut
    for r0, r1 in zip(down, down[1:]):
        if math.dist(r0[1], r1[1]) > 1e-7:
            last_change = r1[0]
    print("      the command stopped %.0f ms after the cut (max_age 100 ms)"
          % (1000 * (last_change - cut)))
    # The controller's 100 ms run from when it took the last state: a frame of the page (17 ms)
    # and the DDS receive thread's delay on a loaded machine come on top, as seen from the cut.
    check(last_change - cut <= 0.15,
          "the command holds within 100 ms of the last fresh input (+ a frame and DDS)")
    held = between(rows, cut + 0.15, join)
    print("      while the link was down: command within %.3f mm, the held object within %.3f mm"
          % (1000 * spread(held), 1000 * spread(held, 2)))
    check(held and spread(held) < 1e-4, "nothing moves on stale input")
    # The arms lag the command by a few mm when it stops: the object settles onto the last valid
    # command (no further), then rests.
    at_cut = between(rows, cut - 0.05, cut)
    lag = math.dist(at_cut[-1][1], at_cut[-1][2]) if at_cut else 0.0
    settled = between(rows, cut + 1.5, join)
    print("      the object lagged the command by %.2f mm at the cut; it moved %.2f mm while the link "
          "was down, %.3f mm in its last 1.5 s" % (1000 * lag, 1000 * spread(held, 2),
                                                  1000 * spread(settled, 2)))
    check(not summary["object_dropped"] and held and spread(held, 2) < lag + 0.001 and
          spread(settled, 2) < 3e-4,
          "the object is not dropped: it settles onto the last valid command and rests")
    waiting = between(rows, join, start + RELEASE_AT)
    print("      after the link returned, before the clutch: command within %.3f mm"
          % (1000 * spread(waiting)))
    check(waiting and spread(waiting) < 1e-4,
          "after the link returns nothing moves before the operator re-engages the clutch")
    after = between(rows, start + RELEASE_AT, start + RUN_FOR)
    resumed = math.dist(after[-1][1], after[0][1]) if after else 0.0
    print("      after the clutch was pressed and released: the command moved %.1f mm"
          % (1000 * resumed))
    check(resumed > 0.003, "motion resumes after the explicit re-engage")


if __name__ == "__main__":
    sys.exit(main())
