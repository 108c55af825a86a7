#!/usr/bin/python3
"""A station's object target moves the object (issue: accepted targets had no effect in bimanual
mode), between processes: bimanual_fw (sim backend, real time, --dds; the remote devices over DDS
and silent, so the station is the only source), bimanual_teleop sending targets, bimanual_record
writing the controller's telemetry. Checks, from object_state.csv:
  - an accepted target in bimanual mode becomes the command at once, SEIKO's adapted pose reaches
    it within its rate limits (3 s) and the object (the arms' measured pose) follows;
  - a second target moves on from there; a rejected one (NaN, out of the workspace) moves nothing.
Then, in a second run (teleop refused straight from bimanual, with the reason; release, then
teleop), from arm_state.csv and object_state.csv:
  - an accepted hand target moves that hand (its command at once, SEIKO's adapted pose and the
    measured hand within 3 s), the other hand stays; a rejected one (NaN) moves nothing.
usage: station_targets.py --fw FW --teleop TELEOP --record RECORD --scenario FILE --domain N
Everything is written in one temporary directory, removed at the end. Run inside netns_run.sh."""
import argparse, csv, math, os, re, shutil, subprocess, sys, tempfile, time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, failures  # noqa: E402  (tests/support: the one copy)


def teleop(a, *words):
    r = subprocess.run([a.teleop, "--domain", a.domain, "--wait", "15"] + list(words),
                       capture_output=True, text=True)
    print("      bimanual_teleop %s -> %d: %s" % (" ".join(words), r.returncode, r.stdout.strip()))
    return r.returncode, time.monotonic()


def rows(path):
    out = []
    for r in csv.DictReader(open(path)):
        t = int(r["stamp_ns"]) * 1e-9
        p = lambda k: [float(r[k + c]) for c in "xyz"]
        out.append((t, p("p_cmd_"), p("p_adapted_"), p("p_meas_")))
    return out


def at(samples, t):
    """The sample at controller time t (the first at or after it)."""
    return next((s for s in samples if s[0] >= t), samples[-1])


def hand_rows(path, arm):
    """(t, commanded, adapted, orientation adapted) of one arm's hand, from arm_state.csv."""
    out = []
    for r in csv.DictReader(open(path)):
        if r.get("arm") != str(arm) or not r.get("q_hand_adapted_z"):
            continue  # another arm, or the last line still being written
        p = lambda k, cs: [float(r[k + c]) for c in cs]
        out.append((int(r["stamp_ns"]) * 1e-9, p("p_hand_cmd_", "xyz"),
                    p("p_hand_adapted_", "xyz"), p("q_hand_adapted_", "wxyz")))
    return out


def start(a, tmp, name, duration):
    """bimanual_record, then bimanual_fw (its station switches to bimanual at 0.02 s)."""
    rec = subprocess.Popen([a.record, "--domain", a.domain, "--out", tmp + "/" + name,
                            "--duration", str(duration + 4), "--topics", "object_state,arm_state",
                            "--quiet"])
    time.sleep(1.0)
    fw = subprocess.Popen([a.fw, "--backend", "sim", "--scenario", a.scenario, "--dds",
                           "--domain", a.domain, "--haptic", "dds", "--duration", str(duration)],
                          stdout=open(tmp + "/" + name + ".log", "w"), stderr=subprocess.STDOUT)
    return rec, fw


def hand_target(a, tmp, procs):
    """Teleop: the left hand 2 cm away from the box (+y, along its pad's outward normal)."""
    rec, fw = start(a, tmp, "teleop", 10)
    procs += [rec, fw]
    time.sleep(2.5)
    # Holding the box, the way out of bimanual is release: the loop refuses teleop, with why.
    r = subprocess.run([a.teleop, "--domain", a.domain, "--wait", "15", "mode", "teleop"],
                       capture_output=True, text=True)
    print("      bimanual_teleop mode teleop (from bimanual) -> %d: %s"
          % (r.returncode, r.stdout.strip().splitlines()[-1:]))
    check(r.returncode == 1 and "not allowed in bimanual (from there: release)" in r.stdout,
          "teleop straight from bimanual is refused by the loop, with the reason")
    rc_release, _ = teleop(a, "mode", "release")
    time.sleep(0.5)
    rc0, _ = teleop(a, "mode", "teleop")
    rc0 = rc0 or rc_release
    time.sleep(1.0)  # the hands hold where they were; the recorder has written their poses
    left = hand_rows(tmp + "/teleop/arm_state.csv", 0)[-1]
    goal = [left[2][0], left[2][1] + 0.02, left[2][2]]
    rc1, t1 = teleop(a, "hand", "left", *map(str, goal), *map(str, left[3]))
    time.sleep(3.5)
    rc2, t2 = teleop(a, "hand", "left", "nan", *map(str, goal[1:]), *map(str, left[3]))
    time.sleep(1.5)
    fw.wait(30)
    rec.wait(30)
    check(rc0 == 0 and rc1 == 0, "the controller takes release, teleop and the hand target")
    check(rc2 == 1, "and rejects a NaN hand target")
    L = hand_rows(tmp + "/teleop/arm_state.csv", 0)
    R = hand_rows(tmp + "/teleop/arm_state.csv", 1)
    # In teleop the measured object is the left hand's frame carried to the CoM: it moves with
    # the measured left hand (the orientation is kept).
    O = rows(tmp + "/teleop/object_state.csv")
    moved = [x - y for x, y in zip(at(O, t1 + 3.0)[3], at(O, t1 - 0.1)[3])]
    cmd, adapted = at(L, t1 + 0.2)[1], at(L, t1 + 3.0)[2]
    print("      hand target %s: command %s at +0.2 s; adapted %s and the measured hand moved %s "
          "at +3 s" % ([round(v, 4) for v in goal], [round(v, 4) for v in cmd],
                       [round(v, 4) for v in adapted], [round(v, 4) for v in moved]))
    check(math.dist(cmd, goal) < 1e-3, "the hand's command is the target at once")
    check(math.dist(adapted, goal) < 0.002, "SEIKO's adapted hand pose reaches it within 3 s")
    check(math.dist(moved, [0.0, 0.02, 0.0]) < 0.003, "and the measured hand follows")
    other = math.dist(at(R, t1 + 3.0)[2], at(R, t1 - 0.1)[2])
    check(other < 0.002, "the right hand stays (%.2f mm)" % (1000 * other))
    before, after = at(L, t2 - 0.1), L[-1]
    check(math.dist(before[1], after[1]) < 1e-4 and math.dist(before[2], after[2]) < 5e-4,
          "the rejected hand target moves nothing (command %.3f mm, adapted %.3f mm)"
          % (1000 * math.dist(before[1], after[1]), 1000 * math.dist(before[2], after[2])))


def main():
    ap = argparse.ArgumentParser()
    for k in ["--fw", "--teleop", "--record", "--scenario", "--domain"]:
        ap.add_argument(k, required=True)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="station_targets.")
    procs = []
    try:
        rec, fw = start(a, tmp, "csv", 18)
        procs += [rec, fw]
        time.sleep(2.5)  # the scenario's station switches to bimanual at 0.02 s
        # The object frame O has the left pad's axes (x along W x, z into the object along -y):
        # at the grasp it is turned +90 deg about x. The targets keep that orientation.
        q = ["0.70710678118654757", "0.70710678118654757", "0", "0"]
        first = [0.47, -0.30, 0.40]
        rc1, t1 = teleop(a, "target", *map(str, first), *q)
        time.sleep(4.0)
        second = [0.50, -0.28, 0.42]
        rc2, t2 = teleop(a, "target", *map(str, second), *q)
        time.sleep(4.0)
        rc3, t3 = teleop(a, "target", "nan", "-0.3", "0.4", *q)
        rc4, t4 = teleop(a, "target", "5.0", "-0.3", "0.4", *q)
        time.sleep(2.0)
        fw.wait(30)
        rec.wait(30)
        check(rc1 == 0 and rc2 == 0, "the controller accepts both targets")
        check(rc3 == 1 and rc4 == 1, "and rejects a NaN and an out-of-workspace target")
        s = rows(tmp + "/csv/object_state.csv")
        for target, t in [(first, t1), (second, t2)]:
            cmd = at(s, t + 0.2)[1]
            adapted, meas = at(s, t + 3.0)[2], at(s, t + 3.0)[3]
            print("      target %s: command %s at +0.2 s; adapted %s, measured %s at +3 s"
                  % (target, [round(v, 4) for v in cmd], [round(v, 4) for v in adapted],
                     [round(v, 4) for v in meas]))
            check(math.dist(cmd, target) < 1e-3, "the command is the target at once")
            check(math.dist(adapted, target) < 0.005, "SEIKO's adapted pose reaches it within 3 s")
            check(math.dist(meas, target) < 0.01, "and the object follows")
        log = open(tmp + "/csv.log").read()
        m = re.search(r"final position \(([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\) m", log)
        truth = [float(v) for v in m.groups()] if m else [math.inf] * 3
        print("      the simulated box ends at %s (the firmware's summary)" % truth)
        check(math.dist(truth, second) < 0.01, "the real (simulated) box is at the last target")
        if failures:  # the firmware's own account
            print("".join("      fw: " + l for l in log.splitlines(True)[-14:]))
        before, after = at(s, t3 - 0.1), s[-1]
        check(math.dist(before[1], after[1]) < 1e-4 and math.dist(before[3], after[3]) < 0.003,
              "the rejected targets move nothing (command %.2f mm, object %.2f mm)"
              % (1000 * math.dist(before[1], after[1]), 1000 * math.dist(before[3], after[3])))
        hand_target(a, tmp, procs)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
        shutil.rmtree(tmp, ignore_errors=True)
    print("FAILED: " + "; ".join(failures) if failures else "all station target checks passed")
    sys.exit(1 if failures else 0)


main()
