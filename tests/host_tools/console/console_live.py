#!/usr/bin/python3
"""bimanual_console live, as an operator uses it: the firmware (sim backend, real time, DDS on
loopback) and the console, then
  - HTTP: the page and three.js are served; a path out of the roots, another Host, a non-GET and a
    WebSocket from another Origin are refused;
  - a WebSocket client: the scene, then frames at the console's rate; bad messages refused with
    their kind and reason and counted; a flood refused by the controller's rate limit while the
    frames keep coming; a mode switch accepted by the controller and read back from telemetry;
  - the page in headless Chromium (software rendering): its canvas draws the robot (non-blank
    pixels), clicking "teleop" then "bimanual" switches the firmware's mode (read back from
    telemetry), and its frame and redraw rates are printed (measured, not asserted).
Everything is written in one temporary directory, removed at the end; the screenshot is copied to
$BIMANUAL_TEST_ARTEFACTS when that is set. Run inside tests/support/netns_run.sh."""
import argparse, http.client, io, json, os, re, shutil, subprocess, sys, tempfile, time

import websocket  # Debian python3-websocket
from PIL import Image  # Debian python3-pil
from selenium import webdriver  # Debian python3-selenium, with chromium and chromium-driver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what, flush=True)
    if not ok:
        failures.append(what)


def http_get(host, port, path, method="GET", headers=None):
    c = http.client.HTTPConnection(host, port, timeout=5)
    c.putrequest(method, path, skip_host=bool(headers and "Host" in headers))
    for k, v in (headers or {}).items():
        c.putheader(k, v)
    c.endheaders()
    r = c.getresponse()
    body = r.read()
    c.close()
    return r.status, body


def frames_for(ws, seconds, until=None):
    """Frames received within `seconds` (stops early when until(frame) holds); other messages."""
    frames, others, end = [], [], time.time() + seconds
    while time.time() < end:
        m = json.loads(ws.recv())
        (frames if m["type"] == "frame" else others).append(m)
        if until and frames and until(frames[-1]):
            break
    return frames, others


def http_checks(host, port):
    status, body = http_get(host, port, "/")
    check(status == 200 and b'<canvas id="scene">' in body, "GET / serves the page")
    check(http_get(host, port, "/three/three.min.js")[0] == 200, "GET three.js (libjs-three)")
    check(http_get(host, port, "/console.js")[0] == 200, "GET /console.js")
    check(http_get(host, port, "/../../etc/passwd")[0] == 404, "a path out of the roots: 404")
    check(http_get(host, port, "/", "POST")[0] == 405, "POST: 405")
    check(http_get(host, port, "/", headers={"Host": "evil.example"})[0] == 403,
          "another Host (DNS rebinding): 403")
    try:
        websocket.create_connection("ws://%s:%d/ws" % (host, port), timeout=5,
                                    origin="http://evil.example").close()
        check(False, "a WebSocket from another Origin is refused")
    except websocket.WebSocketBadStatusException:
        check(True, "a WebSocket from another Origin is refused")


def ws_checks(url):
    ws = websocket.create_connection(url.replace("http://", "ws://") + "ws", timeout=5)
    scene = json.loads(ws.recv())
    check(scene["type"] == "scene" and scene["joints"] == 7, "the scene comes first")
    frames, _ = frames_for(ws, 3.0)
    rate = len(frames) / 3.0
    print("      frames per second to a page: %.1f (console --rate 30)" % rate)
    check(20 <= rate <= 40, "frames at the console's rate")
    check(all(len(f["arms"]) == 2 for f in frames[5:]), "frames carry both arms")
    bad = ["not json", json.dumps({"op": "fly"}), "x" * 5000,
           json.dumps({"op": "target", "position": [0.5, "nan", 0.3], "orientation": [1, 0, 0, 0]}),
           json.dumps({"op": "target", "position": [9.5, 0, 0.3], "orientation": [1, 0, 0, 0]})]
    for b in bad:
        ws.send(b)
    frames, others = frames_for(ws, 1.5)
    kinds = [m["kind"] for m in others if m["type"] == "refused"]
    check(kinds == ["malformed", "unknown operation", "too large", "bad field",
                    "rejected by the command validator"], "bad messages refused: %s" % kinds)
    check(frames and frames[-1]["bridge"]["refused_total"] == 5, "and counted")
    for i in range(60):
        ws.send(json.dumps({"op": "target", "position": [0.5, -0.3, 0.36], "orientation": [1, 0, 0, 0]}))
    frames, others = frames_for(ws, 2.0)
    limited = sum(1 for m in others if m["type"] == "refused" and "rate limit" in m["reason"])
    print("      flood of 60 targets: %d refused by the rate limit" % limited)
    check(limited >= 50 and len(frames) > 30, "a flood is refused and the frames keep coming")
    ws.send(json.dumps({"op": "mode", "mode": "release", "id": "r"}))
    frames, others = frames_for(ws, 4.0, until=lambda f: f.get("mode") == "release")
    verdicts = [m for m in others if m["type"] == "verdict" and m["id"] == "r"]
    check(verdicts and verdicts[0]["accepted"], "the controller accepts 'release'")
    check(frames and frames[-1].get("mode") == "release", "telemetry reads back mode release")
    return ws


def page_checks(url, tmp):
    o = webdriver.ChromeOptions()
    for a in ["--headless=new", "--no-sandbox", "--window-size=1400,860", "--disable-dev-shm-usage",
              "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
              "--user-data-dir=" + os.path.join(tmp, "chromium")]:
        o.add_argument(a)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    try:
        d.set_script_timeout(60)
        d.get(url)
        end = time.time() + 20
        while time.time() < end and d.execute_script("return window.consoleStats.frames") < 60:
            time.sleep(0.2)
        stats = lambda: d.execute_script(
            "const s = window.consoleStats; return {frames: s.frames, rendered: s.rendered, "
            "mode: s.frame && s.frame.mode}")
        s0, t0 = stats(), time.time()
        time.sleep(5)
        s1, t1 = stats(), time.time()
        fps = (s1["frames"] - s0["frames"]) / (t1 - t0)
        rps = (s1["rendered"] - s0["rendered"]) / (t1 - t0)
        cost = d.execute_script("return [window.consoleStats.applyMs, window.consoleStats.renderMs]")
        print("      page (headless Chromium, SwiftShader): %.1f frames/s received, %.1f redraws/s "
              "(apply a frame %.1f ms, draw the views %.1f ms)" % (fps, rps, cost[0], cost[1]))
        check(s1["rendered"] > 0 and fps > 10, "the page receives frames and redraws")
        png = os.path.join(tmp, "console.png")
        d.save_screenshot(png)
        canvas = d.find_element(By.ID, "scene")
        r = canvas.rect
        img = Image.open(png).convert("RGB").crop((int(r["x"]), int(r["y"]),
                                                   int(r["x"] + r["width"]), int(r["y"] + r["height"])))
        background = img.getpixel((2, img.height // 2))
        px = list(img.getdata())
        drawn = sum(1 for p in px if sum(abs(a - b) for a, b in zip(p, background)) > 60) / len(px)
        print("      canvas pixels not background: %.1f %%" % (100 * drawn))
        check(drawn > 0.05, "the 3D canvas draws the scene (non-blank pixels)")
        for mode in ["teleop", "bimanual"]:
            d.find_element(By.CSS_SELECTOR, 'button[data-mode="%s"]' % mode).click()
            end = time.time() + 5
            while time.time() < end and stats()["mode"] != mode:
                time.sleep(0.1)
            check(stats()["mode"] == mode, "clicking '%s' switches the firmware (telemetry)" % mode)
            check(d.find_element(By.ID, "verdict").text == "accepted",
                  "the page shows the controller's verdict")
        art = os.environ.get("BIMANUAL_TEST_ARTEFACTS")
        if art:  # the page in bimanual mode, as the README shows it
            time.sleep(3)
            d.save_screenshot(png)
            os.makedirs(art, exist_ok=True)
            shutil.copy(png, os.path.join(art, "console.png"))
            print("      screenshot: " + os.path.join(art, "console.png"))
    finally:
        d.quit()


def main():
    ap = argparse.ArgumentParser()
    for a in ["--fw", "--console", "--scenario", "--domain"]:
        ap.add_argument(a, required=True)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="console_live.")
    procs = []
    try:
        fw_log = open(os.path.join(tmp, "fw.log"), "w")
        procs.append(subprocess.Popen([a.fw, "--backend", "sim", "--scenario", a.scenario,
                                       "--dds", "--domain", a.domain, "--duration", "300"],
                                      stdout=fw_log, stderr=subprocess.STDOUT))
        con = subprocess.Popen([a.console, "--scenario", a.scenario, "--domain", a.domain,
                                "--port", "0", "--duration", "290"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        procs.append(con)
        line = con.stdout.readline()
        print("      " + line.strip())
        m = re.search(r"http://([0-9.]+):(\d+)/", line)
        if not m:
            print(con.stdout.read())
            sys.exit("FAIL: the console printed no URL")
        url, host, port = m.group(0), m.group(1), int(m.group(2))
        time.sleep(1.0)  # DDS discovery on loopback
        http_checks(host, port)
        ws_checks(url).close()
        page_checks(url, tmp)
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(tmp, ignore_errors=True)
    print("FAILED: " + "; ".join(failures) if failures else "all console checks passed")
    sys.exit(1 if failures else 0)


main()
