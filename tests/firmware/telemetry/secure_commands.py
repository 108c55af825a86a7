#!/usr/bin/python3
"""Who may move the robot (DDS Security), between processes on two hosts: two network namespaces
this test makes, joined by a veth pair, the robot (bimanual_fw: sim backend, real time, --dds,
--security) in one and the operator station (bimanual_teleop, bimanual_record) in the other; DDS
crosses the veth link by unicast (no multicast). Checks:
  - start-up: a tampered permissions file, an expired certificate and a wrong private key each stop
    bimanual_fw (exit 1) with an error naming the file and what is wrong;
  - a participant without security, one with a certificate from another CA, and the observer
    identity each try a mode switch and an object target: nothing reaches the controller (the
    permitted station's verdict afterwards counts 1 accepted, 0 rejected in all), and the
    controller's report names the refused participants;
  - the observer may read: bimanual_record with the observer identity records arm states;
  - the permitted station's command is accepted across the link.
usage: secure_commands.py --fw FW --teleop TELEOP --record RECORD --scenario FILE --security-sh SH
Needs root (network namespaces); it fails, never skips, without. Everything it writes is in one
temporary directory, removed at the end, and the namespaces go with it."""
import argparse, os, shutil, subprocess, sys, tempfile, time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from netns_link import Link  # noqa: E402  (tests/support: the one copy)
from checks import check, failures  # noqa: E402

DOMAIN = "41"


def sh(*cmd):
    subprocess.run(list(cmd), check=True)


def make_sites(a, tmp):
    def make(name, *extra):
        sh(a.security_sh, os.path.join(tmp, name), *extra)
        return os.path.join(tmp, name)
    sites = {"lab": make("lab", "--site", "lab"), "other": make("other", "--site", "elsewhere")}
    sites["expired"] = make("expired", "--ca", sites["lab"], "--site", "lab", "--not-before",
                            "20200101000000Z", "--not-after", "20210101000000Z")
    for bad in ("tampered", "wrong_key"):
        sites[bad] = os.path.join(tmp, bad)
        shutil.copytree(sites["lab"], sites[bad])
    p7s = os.path.join(sites["tampered"], "controller", "permissions.p7s")
    text = open(p7s).read()
    open(p7s, "w").write(text.replace("<topic>rt/bimanual/command</topic>",
                                      "<topic>rt/bimanual/commands</topic>", 1))
    shutil.copy(os.path.join(sites["lab"], "station", "identity_key.pem"),
                os.path.join(sites["wrong_key"], "controller", "identity_key.pem"))
    return sites


def fw_cmd(a, link, cfg, site, duration):
    return ["ip", "netns", "exec", link.robot, a.fw, "--backend", "sim", "--scenario", a.scenario,
            "--dds", "--domain", DOMAIN, "--dds-config", cfg, "--security", site, "--duration",
            str(duration)]


def startup_refusals(a, link, cfg, sites):
    cases = [("tampered", "controller/permissions.p7s: its signature does not verify"),
             ("expired", "controller/identity.pem: the certificate expired on Jan  1 00:00:00 2021"),
             ("wrong_key", "controller/identity_key.pem: this private key does not belong to the "
                           "certificate")]
    for site, message in cases:
        r = subprocess.run(fw_cmd(a, link, cfg, sites[site], 3), capture_output=True, text=True,
                           timeout=60)
        err = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        print("      %s: exit %d: %s" % (site, r.returncode, err))
        check(r.returncode == 1 and (sites[site] + "/" + message) in r.stderr,
              "a %s file stops the firmware at start, naming it" % site.replace("_", " "))


def teleop(a, link, cfg, words, security=None, identity=None, wait=4):
    cmd = ["ip", "netns", "exec", link.station, a.teleop, "--domain", DOMAIN, "--dds-config", cfg,
           "--wait", str(wait)]
    if security:
        cmd += ["--security", security]
    if identity:
        cmd += ["--identity", identity]
    start = time.monotonic()
    r = subprocess.run(cmd + words, capture_output=True, text=True, timeout=60)
    print("      (%.1f s)" % (time.monotonic() - start))
    last = (r.stdout + r.stderr).strip().splitlines()
    print("      teleop %s%s %s -> %d: %s" % (os.path.basename(security or "(unsecured)"),
                                             "/" + identity if identity else "", " ".join(words),
                                             r.returncode, last[-1] if last else ""))
    return r


def main():
    ap = argparse.ArgumentParser()
    for k in ["--fw", "--teleop", "--record", "--scenario", "--security-sh"]:
        ap.add_argument(k, required=True)
    a = ap.parse_args()
    if os.geteuid() != 0:
        print("FAIL  needs root to make network namespaces (this test never skips)")
        return 1
    tmp = tempfile.mkdtemp(prefix="secure_commands.")
    link, fw = None, None
    try:
        link = Link()
        robot_cfg = link.dds_config(link.robot, os.path.join(tmp, "robot.xml"))
        station_cfg = link.dds_config(link.station, os.path.join(tmp, "station.xml"))
        sites = make_sites(a, tmp)
        startup_refusals(a, link, robot_cfg, sites)

        fw_log = os.path.join(tmp, "fw.log")
        fw = subprocess.Popen(fw_cmd(a, link, robot_cfg, sites["lab"], 35),
                              stdout=open(fw_log, "w"), stderr=subprocess.STDOUT)
        time.sleep(2.5)
        intruders = [(None, None), (sites["other"], "station"), (sites["lab"], "observer")]
        target = ["target", "0.47", "-0.30", "0.40", "0.7071", "0.7071", "0", "0"]
        for security, identity in intruders:
            for words in (["mode", "release"], target):
                r = teleop(a, link, station_cfg, words, security, identity)
                check(r.returncode == 3, "%s cannot send '%s'" % (
                    (os.path.basename(security) + "/" + identity) if security else "unsecured",
                    words[0]))
        rec_dir = os.path.join(tmp, "record")
        rec = subprocess.run(["ip", "netns", "exec", link.station, a.record, "--domain", DOMAIN,
                              "--dds-config", station_cfg, "--security", sites["lab"], "--out",
                              rec_dir, "--duration", "3", "--topics", "arm_state", "--quiet"],
                             capture_output=True, text=True, timeout=60)
        rows = sum(1 for _ in open(os.path.join(rec_dir, "arm_state.csv"))) - 1 \
            if os.path.exists(os.path.join(rec_dir, "arm_state.csv")) else 0
        print("      observer recorded %d arm states in 3 s (exit %d)" % (rows, rec.returncode))
        check(rec.returncode == 0 and rows > 100, "the observer identity reads telemetry")
        # Authentication and secure discovery take a few seconds here: a longer wait.
        r = teleop(a, link, station_cfg, ["mode", "bimanual"], sites["lab"], "station", wait=15)
        check(r.returncode in (0, 1) and "(accepted 1, rejected 0 so far)" in r.stdout,
              "the permitted station reaches the controller, the first command it ever took")
        fw.wait(timeout=60)
        log = open(fw_log).read()
        print("".join("      fw: " + l + "\n" for l in log.splitlines() if "DDS" in l))
        check(fw.returncode == 0, "the secured firmware ran to its end")
        check("station commands over DDS: 1 accepted, 0 rejected" in log,
              "nothing but the permitted station's command reached the controller")
        check("refused 2 without security" in log and "has no security" in log,
              "the controller names the unsecured participants it refused (one per teleop run)")
        check("did not authenticate" in log,
              "the controller names the participant that did not authenticate (another CA)")
    finally:
        if fw is not None and fw.poll() is None:
            fw.kill()
        if link is not None:
            link.close()
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
