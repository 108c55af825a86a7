#!/usr/bin/python3
"""What the operator console costs the control loop (a measurement, not a test): bimanual_fw runs
the box-translation scenario in real time with the remote devices over DDS (--haptic dds) for
--seconds, three ways: alone; with bimanual_console bridging (one WebSocket client reading
frames); with the console and its page open in headless Chromium (software rendering), whose
handles send their states. Prints the loop's cycle-time p50/p99/max, its overruns and allocations
from each run's summary, and the page's frame and redraw rates.
usage: console_load.py --fw BIMANUAL_FW --console BIMANUAL_CONSOLE [--seconds 60] [--domain 175]
                       [--repeat N] [--pin]
--pin runs the firmware on CPU 1 and the console and the browser on CPU 0 (taskset), as a control
computer keeps its loop's core for the loop. Everything is written in one temporary directory,
removed at the end. Measure on a quiet machine."""
import argparse, json, os, shutil, subprocess, sys, tempfile, threading, time

import websocket  # Debian python3-websocket
from selenium import webdriver  # Debian python3-selenium, chromium, chromium-driver
from selenium.webdriver.chrome.service import Service

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from console_url import read_url, ws_url  # noqa: E402  (tests/support: the one copy)

SCENARIO = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "../../config/scenarios/box_translation.yaml")



def drain(ws):
    try:
        while True:
            ws.recv()
    except Exception:  # the console closed: the run is over
        return


def run(a, tmp, name, with_console, with_page):
    summary = os.path.join(tmp, name + ".json")
    loop_cpu = ["taskset", "-c", "1"] if a.pin else []
    other_cpu = ["taskset", "-c", "0"] if a.pin else []
    fw = subprocess.Popen(loop_cpu + [a.fw, "--backend", "sim", "--scenario", SCENARIO, "--dds", "--domain",
                           a.domain, "--haptic", "dds", "--duration", str(a.seconds),
                           "--summary", summary],
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    con, page, reader, rates = None, None, None, ""
    try:
        if with_console:
            con = subprocess.Popen(other_cpu + [a.console, "--scenario", SCENARIO, "--domain", a.domain,
                                    "--port", "0", "--duration", str(a.seconds + 5)],
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            url = read_url(con).group(0)
            time.sleep(1.0)
            ws = websocket.create_connection(ws_url(url), timeout=5)
            reader = threading.Thread(target=drain, args=(ws,), daemon=True)
            reader.start()
            if with_page:
                o = webdriver.ChromeOptions()
                for arg in ["--headless=new", "--no-sandbox", "--window-size=1400,860",
                            "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                            "--disable-gpu-compositing", "--disable-background-timer-throttling",
                            "--disable-renderer-backgrounding",
                            "--disable-backgrounding-occluded-windows",
                            "--user-data-dir=" + tmp + "/chromium"]:
                    o.add_argument(arg)
                if a.pin:
                    o.binary_location = os.path.join(tmp, "chromium-cpu0")
                    with open(o.binary_location, "w") as f:
                        f.write('#!/bin/sh\nexec taskset -c 0 /usr/bin/chromium "$@"\n')
                    os.chmod(o.binary_location, 0o755)
                page = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
                page.get(url)
                time.sleep(a.seconds / 2)
                stats = lambda: page.execute_script(
                    "return [window.consoleStats.frames, window.consoleStats.rendered]")
                s0, t0 = stats(), time.time()
                time.sleep(5)
                s1, t1 = stats(), time.time()
                rates = ", page %.1f frames/s, %.1f redraws/s" % (
                    (s1[0] - s0[0]) / (t1 - t0), (s1[1] - s0[1]) / (t1 - t0))
        fw.wait(a.seconds + 60)
    finally:
        if page:
            page.quit()
        if con:
            con.terminate()
            con.wait(10)
        if fw.poll() is None:
            fw.kill()
    s = json.load(open(summary))
    t = s["cycle_time_us"]
    print("%-34s cycle p50 %5.1f us, p99 %5.1f us, max %7.1f us, overruns %d, allocations %d%s"
          % (name, t["p50"], t["p99"], t["max"], s["overruns"],
             s["allocations_after_init"], rates), flush=True)
    return t["p99"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fw", required=True)
    ap.add_argument("--console", required=True)
    ap.add_argument("--seconds", type=int, default=60)
    ap.add_argument("--domain", default="175")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--pin", action="store_true")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="console_load.")
    try:
        p99 = {"alone": [], "console": [], "page": []}
        for _ in range(a.repeat):  # interleaved, so that a drift of the machine hits all three
            p99["alone"].append(run(a, tmp, "firmware alone", False, False))
            p99["console"].append(run(a, tmp, "with the console (one reader)", True, False))
            p99["page"].append(run(a, tmp, "with the console and its page", True, True))
        mean = {k: sum(v) / len(v) for k, v in p99.items()}
        print("mean p99 over %d: alone %.1f us; console %+.1f %%; console and page %+.1f %%%s"
              % (a.repeat, mean["alone"], 100 * (mean["console"] / mean["alone"] - 1),
                 100 * (mean["page"] / mean["alone"] - 1), " (pinned)" if a.pin else ""))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


main()
