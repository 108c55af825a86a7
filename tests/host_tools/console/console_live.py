#!/usr/bin/python3
"""bimanual_console live, as an operator uses it: the firmware (sim backend, real time, DDS on
loopback, the remote operator's devices from the console: --haptic dds) and the console, then
  - HTTP: the page and three.js are served; a path out of the roots, another Host, a non-GET and a
    WebSocket from another Origin are refused;
  - a WebSocket client: the scene, then frames at the console's rate; bad messages refused with
    their kind and reason and counted; a flood refused by the controller's rate limit while the
    frames keep coming; a mode switch accepted by the controller and read back from telemetry;
  - the page in headless Chromium (software rendering): its canvas draws the robot (non-blank
    pixels), its frame and redraw rates are printed (measured, not asserted); clicking "release",
    "teleop" (the station's hand targets bring the pads back) and "bimanual" switches the
    firmware's mode (read back from telemetry);
  - driving: a scripted mouse drag of the right handle lifts the box and pushes it more than 2 cm
    along the drag, on into the shoulder limit, where the green and the transparent box separate
    while the box stops; closing the page holds the command within 100 ms with no motion after;
    the page opened again is held until the clutch is pressed and released, then drives again.
Everything is written in one temporary directory, removed at the end; the screenshot is copied to
$BIMANUAL_TEST_ARTEFACTS when that is set. Run inside tests/support/netns_run.sh."""
import argparse, http.client, io, json, math, os, re, shutil, subprocess, sys, tempfile, threading
import time

import websocket  # Debian python3-websocket
from PIL import Image  # Debian python3-pil
from selenium import webdriver  # Debian python3-selenium, with chromium and chromium-driver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from console_url import read_url, ws_url  # noqa: E402  (tests/support: the one copy)
from checks import check, failures  # noqa: E402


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


class Monitor(threading.Thread):
    """Every frame a second WebSocket client receives, with its arrival time: the test's view of
    the controller's telemetry while the page drives."""

    def __init__(self, url):
        super().__init__(daemon=True)
        self.ws = websocket.create_connection(ws_url(url), timeout=5)
        self.frames, self.others, self.lock = [], [], threading.Lock()
        self.stopped = None  # why the monitor stopped listening, if it did

    def run(self):
        while True:
            try:
                m = json.loads(self.ws.recv())
            except websocket.WebSocketTimeoutException:
                # 5 s without a message (the console or this process starved): keep listening;
                # leaving here froze the test's view of the robot for the rest of the run.
                print("      monitor: no message for 5 s, still listening")
                continue
            except Exception as e:  # closed, or not JSON: say so, every later check is blind
                self.stopped = repr(e)
                print("      monitor: stopped listening: %s" % self.stopped)
                return
            if m.get("type") == "frame" and "object" in m:
                with self.lock:
                    self.frames.append((time.time(), m))
            elif m.get("type") in ("control", "refused"):
                with self.lock:
                    self.others.append(m)

    def last(self):
        with self.lock:
            return self.frames[-1][1] if self.frames else {}

    def since(self, t):
        with self.lock:
            return [(a, f) for a, f in self.frames if a >= t]


def position(f, which):
    return f["object"][which][:3]


def dist(a, b):
    return math.dist(a, b)


def link(f, hand):
    d = (f.get("devices") or [None, None])[hand]
    return d["link"] if d else None


def press(d, at, ctrl=False, alt=False):
    a = ActionChains(d)
    if ctrl:
        a.key_down(Keys.CONTROL)
    if alt:
        a.key_down(Keys.ALT)
    a.w3c_actions.pointer_action.move_to_location(int(at["x"]), int(at["y"]))
    a.w3c_actions.pointer_action.pointer_down()
    a.perform()


def move(d, at):
    a = ActionChains(d)
    a.w3c_actions.pointer_action.move_to_location(int(at["x"]), int(at["y"]))
    a.perform()


def release(d, ctrl=False, alt=False):
    a = ActionChains(d)
    a.w3c_actions.pointer_action.pointer_up()
    if ctrl:
        a.key_up(Keys.CONTROL)
    if alt:
        a.key_up(Keys.ALT)
    a.perform()


def clutch(d, held=0.3, after=0.3):
    """Presses and releases the clutch (Space), held for `held` s, then waits `after` s."""
    ActionChains(d).key_down(Keys.SPACE).pause(held).key_up(Keys.SPACE).perform()
    time.sleep(after)


def engage(d, mon):
    """The operator re-engages the clutch if the controller is holding: a software-rendered page
    on two cores stalls now and then for longer than the link's 100 ms (a screenshot, a shader
    compiled for a new object, a redraw waiting for SwiftShader), and the controller then holds
    until the clutch, as it must. A stall during the clutch itself asks for another."""
    for _ in range(3):
        if link(mon.last(), 1) != "live":
            clutch(d)
        end = time.time() + 3
        while time.time() < end and link(mon.last(), 1) != "live":
            time.sleep(0.1)
        if link(mon.last(), 1) == "live":
            return True
    return False


def hold_handle(d, mon, seconds):
    """Holds the handle where it is for `seconds`, re-engaging the clutch (as the page asks the
    operator to) whenever a stall of the page has made the controller hold; returns how often."""
    end, again = time.time() + seconds, 0
    while time.time() < end:
        if link(mon.last(), 1) == "re-engage clutch":
            again += 1
            clutch(d, held=0.1, after=0)
        time.sleep(0.05)
    if again:
        print("      (the clutch re-engaged %d times while holding the handle)" % again)
    return again


def links_since(mon, t0):
    """The right device's link states since t0, each change once (for a failure's report)."""
    seen = [(round(t - t0, 2), link(f, 1)) for t, f in mon.since(t0)]
    return [x for i, x in enumerate(seen) if i == 0 or x[1] != seen[i - 1][1]]


def stalls(d):
    """The page's device-stream stalls over 50 ms, as (seconds ago, ms), for a failure's report."""
    now, gaps = d.execute_script(
        "return [performance.now() / 1000, window.consoleHandles.stalls]")
    return [(round(now - t, 1), ms) for t, ms in gaps]


def reengage_checks(d, url, mon):
    """The page opened again after a link loss: nothing moves until the clutch is re-engaged."""
    d.get(url)
    end = time.time() + 20
    while time.time() < end and link(mon.last(), 1) != "re-engage clutch":
        time.sleep(0.2)
    check(link(mon.last(), 1) == "re-engage clutch", "the link is back, held until the clutch")
    end, shown = time.time() + 3, ""
    while time.time() < end and "press and release Space" not in shown:  # panels: 5 per second
        shown = d.find_element(By.ID, "devices").text
        time.sleep(0.1)
    check("press and release Space" in shown, "the page says so: %s" % shown.splitlines()[-1:])
    # The runaway command is far beyond the limit (how far depends on the page's timing), and the
    # right handle is drawn on it, maybe out of view: a station target on the adapted pose (the
    # latest source wins and the device re-anchors on it) brings it back where the object is.
    adapted = mon.last()["object"]["adapted"]
    d.execute_script("send(arguments[0])", {"op": "target", "position": adapted[:3],
                                            "orientation": adapted[3:]})
    end = time.time() + 3
    while time.time() < end and dist(position(mon.last(), "commanded"), adapted[:3]) > 0.01:
        time.sleep(0.1)
    check(dist(position(mon.last(), "commanded"), adapted[:3]) <= 0.01,
          "a station target on the adapted pose takes the runaway command back")
    screen = lambda hand, dw=(0, 0, 0): d.execute_script(
        "return window.consoleHandles.screen(arguments[0], arguments[1])", hand, list(dw))
    before = mon.last()
    press(d, screen(1))
    move(d, screen(1, (-0.03, 0, 0)))
    time.sleep(1.5)
    now = mon.last()
    moved = dist(position(now, "commanded"), position(before, "commanded"))
    print("      dragged before re-engaging: the command moved %.2f mm" % (1000 * moved))
    check(moved < 1e-4, "a drag before the clutch is re-engaged moves nothing")
    release(d)
    check(engage(d, mon), "pressing and releasing the clutch resumes")
    before = mon.last()
    press(d, screen(1))
    move(d, screen(1, (-0.03, 0, 0)))
    hold_handle(d, mon, 1.5)
    release(d)
    moved = dist(position(mon.last(), "commanded"), position(before, "commanded"))
    print("      dragged after re-engaging: the command moved %.1f mm" % (1000 * moved))
    check(moved > 0.02, "then the handle drives again")
    modes_checks(d, mon, screen)


def modes_checks(d, mon, screen):
    """The right device's translation switched to pose mode from the page: the handle's
    displacement is then the command's (it stays where it is released), and back to twist."""
    mode = lambda: (mon.last()["object"].get("command_modes") or [{}, {}])[1].get("translation")
    toggle = d.find_element(By.CSS_SELECTOR, '#device-modes button[data-hand="1"][data-part="translation"]')
    toggle.click()
    end = time.time() + 3
    while time.time() < end and mode() != "pose":
        time.sleep(0.1)
    check(mode() == "pose", "the page switches the right translation to pose mode (telemetry)")
    time.sleep(0.5)
    check(engage(d, mon), "the right device is live")
    t0 = time.time()
    before = position(mon.last(), "commanded")
    press(d, screen(1))
    move(d, screen(1, (0.0, 0.02, 0)))
    time.sleep(1.0)
    release(d)
    time.sleep(1.5)
    moved = [a - b for a, b in zip(position(mon.last(), "commanded"), before)]
    offset = d.execute_script("return window.consoleHandles.offset(1)")
    print("      pose mode: the handle rests at %s m, the command moved %s m"
          % ([round(v, 3) for v in offset], [round(v, 3) for v in moved]))
    check(abs(offset[1] - 0.02) < 0.003 and abs(moved[1] - offset[1]) < 0.003,
          "in pose mode the handle stays where released and the command moved with it (link: %s)"
          % links_since(mon, t0))
    toggle.click()
    end = time.time() + 3
    while time.time() < end and mode() != "twist":
        time.sleep(0.1)
    check(mode() == "twist", "and back to twist mode")


def drive_checks(d, mon, tmp):
    """The right handle, dragged with the mouse as an operator drags it, drives the object through
    the controller's remote device (bimanual_fw --haptic dds); then the page closes."""
    screen = lambda hand, dw=(0, 0, 0): d.execute_script(
        "return window.consoleHandles.screen(arguments[0], arguments[1])", hand, list(dw))
    # The operator engages the clutch first: a screenshot stalls a software-rendered page for
    # longer than the link age, so the controller may be holding ("re-engage clutch") already.
    check(engage(d, mon), "the controller's right remote device is live (feedback)")
    # Lift the box off the table: Ctrl+drag the handle 2 cm up for a second (twist mode).
    press(d, screen(1), ctrl=True)
    move(d, screen(1, (0, 0, 0.02)))
    hold_handle(d, mon, 1.0)
    release(d, ctrl=True)
    time.sleep(1.5)
    start = position(mon.last(), "measured")
    # Push it forward: drag 3 cm along +x (Alt: along x only, as the pixels are not exact) and hold.
    target = screen(1, (0.03, 0, 0))
    press(d, screen(1), alt=True)
    move(d, target)
    t0 = time.time()
    hold_handle(d, mon, 2.5)
    offset = d.execute_script("return window.consoleHandles.offset(1)")
    n = math.hypot(*offset) or 1.0
    moved = sum((a - b) * o / n for a, b, o in zip(position(mon.last(), "measured"), start, offset))
    print("      dragged the right handle by (%.3f, %.3f, %.3f) m: the object moved %.3f m along it"
          % (*offset, moved))
    gaps = stalls(d)
    print("      the page's device stream while dragging: %d gaps over 50 ms, the longest %d ms "
          "(the controller holds after 100 ms)" % (len(gaps), max([g for _, g in gaps] or [0])))
    check(moved > 0.02, "a drag of the right handle moves the object > 2 cm in its direction "
          "(link: %s; page stalls: %s)" % (links_since(mon, t0 - 4), gaps))
    # Hold on into the shoulder limit: the command runs on, SEIKO's adaptation and the object stop.
    hold_handle(d, mon, 9.0)
    recent = mon.since(time.time() - 1.5)
    speed = dist(position(recent[-1][1], "measured"), position(recent[0][1], "measured")) / \
        max(1e-3, recent[-1][0] - recent[0][0])
    gap = d.execute_script("return robot.commanded.position.distanceTo(robot.adapted.position)")
    ratio = d.execute_script("return window.consoleStats.scene.torque_limit_ratio")
    shoulder = max(abs(a["tau"][1]) / (ratio[a["index"] * 7 + 1] * a["tau_limit"][1])
                   for a in mon.last()["arms"])
    shown = d.find_element(By.ID, "object").text
    print("      at the shoulder limit: boxes %.3f m apart on the page, object speed %.1f mm/s, "
          "shoulder torque %.3f of its configured limit (%s)" % (gap, 1000 * speed, shoulder, shown))
    # SEIKO settles a runaway command slightly inside the limit (0.95-1.00 measured): the object's
    # pose trades the far target against its other costs.
    check(shoulder > 0.9, "the shoulder is at its configured limit (within 10 %)")
    check(gap > 0.03, "dragging on into the shoulder limit separates the green and the transparent box")
    check(speed < 0.005, "while the object stops")
    png = os.path.join(tmp, "console.png")
    d.save_screenshot(png)
    # Close the page (still dragging): the controller must hold within its link age.
    t_close = time.time()
    d.get("about:blank")
    ActionChains(d).reset_actions()  # the drag's button and Alt, released on the blank page
    time.sleep(3.0)
    after = mon.since(t_close)
    lost = [a for a, f in after if link(f, 1) == "lost"]
    check(bool(lost), "the controller reports the right device's link lost")
    if not lost:
        return png
    moving = [a for (a, f), (_, g) in zip(after, after[1:])
              if dist(position(f, "commanded"), position(g, "commanded")) > 2e-4]
    hold = (max(moving) if moving else t_close) - t_close
    later = [f for a, f in after if a >= lost[0] + 0.5]
    drift = max(dist(position(f, "measured"), position(later[0], "measured")) for f in later)
    creep = max(dist(position(f, "commanded"), position(later[0], "commanded")) for f in later)
    print("      page closed: command frozen %.0f ms after (link lost at %.0f ms), then the command "
          "moved %.2f mm and the object %.2f mm" % (1000 * hold, 1000 * (lost[0] - t_close),
                                                     1000 * creep, 1000 * drift))
    check(hold < 0.1 + 0.1, "closing the page holds the command within 100 ms (+ a frame and DDS)")
    check(creep < 1e-4 and drift < 0.003, "no motion after")
    return png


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
    ws = websocket.create_connection(ws_url(url), timeout=5)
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
    bad_devices = [
        {"op": "device", "hand": "middle"},
        {"op": "device", "hand": "right", "position": [0.5, 0, 0], "orientation": [1, 0, 0, 0],
         "velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "clutch": False},
        {"op": "device", "hand": "right", "position": [0, 0, 0], "orientation": [0.5, 0, 0, 0],
         "velocity": [0, 0, 0], "angular_velocity": [0, 0, 0], "clutch": False}]
    for b in bad_devices:
        ws.send(json.dumps(b))
    frames, others = frames_for(ws, 1.0)
    reasons = [m["reason"] for m in others if m["type"] == "refused"]
    print("      bad device states: %s" % reasons)
    check(len(reasons) == 3 and "outside the device workspace" in reasons[1] and
          "unit quaternion" in reasons[2], "bad device states refused with the reason")
    # A valid request the state machine refuses (bimanual leaves only by release): not applied,
    # and the event says so.
    ws.send(json.dumps({"op": "mode", "mode": "idle", "id": "r"}))
    frames, others = frames_for(ws, 3.0, until=lambda f: any(
        "request idle refused: not allowed in bimanual" in e for e in f["events"]))
    verdicts = [m for m in others if m["type"] == "verdict" and m["id"] == "r"]
    check(verdicts and verdicts[0]["accepted"], "the validator passes 'idle'")
    check(frames and frames[-1].get("mode") == "bimanual" and
          "request idle refused: not allowed in bimanual" in frames[-1]["events"][-1],
          "the state machine refuses it from bimanual, in telemetry: %s" %
          (frames[-1]["events"][-1:] if frames else None))
    return ws


def page_checks(url, tmp, mon):
    o = webdriver.ChromeOptions()
    for a in ["--headless=new", "--no-sandbox", "--window-size=1400,860", "--disable-dev-shm-usage",
              "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
              # No GPU here: WebGL on SwiftShader, and the compositor in software rather than on
              # SwiftShader's GL emulation (which halves the page's redraw rate on two cores).
              "--disable-gpu-compositing",
              # The page is the operator's live device: its 60 Hz timer must not be throttled as
              # a background page's (Chromium 156.0.8078.149 does, in headless: 1 s gaps, a lost
              # link every time).
              "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
              "--disable-backgrounding-occluded-windows",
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
        quality = d.execute_script("return window.consoleStats.quality")
        print("      page (headless Chromium, SwiftShader, %s quality): %.1f frames/s received, %.1f "
              "redraws/s (apply a frame %.1f ms, draw the views %.1f ms)"
              % (quality, fps, rps, cost[0], cost[1]))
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
        # One page controls: the monitor, a second client, watches and cannot command.
        control = d.execute_script("return document.getElementById('control').textContent")
        mon.ws.send(json.dumps({"op": "mode", "mode": "idle", "id": "m1"}))
        time.sleep(0.5)
        with mon.lock:
            states = [m["state"] for m in mon.others if m["type"] == "control"]
            kinds = [m["kind"] for m in mon.others if m["type"] == "refused"]
        print("      the page shows '%s'; the monitor was told %s, its command refused as %s"
              % (control, states, kinds))
        check(control == "you control" and states[-1:] == ["watching"] and kinds == ["watching"],
              "the page controls; a second client watches and its command is refused")
        # Let go and take the box again: release backs the pads off, teleop takes the station's
        # hand targets (the grasp poses the scenario started with), bimanual grasps again.
        grasp = [a["hand"] for a in sorted(mon.last()["arms"], key=lambda a: a["index"])]
        for mode in ["release", "teleop", "bimanual"]:
            if mode == "bimanual":
                for hand, X in zip(["left", "right"], grasp):
                    # From the page: it controls the robot, the monitor only watches.
                    d.execute_script("send(arguments[0])", {"op": "hand", "hand": hand,
                                                            "position": X[:3],
                                                            "orientation": X[3:]})
                time.sleep(2.0)
                hands = [a["hand"] for a in sorted(mon.last()["arms"], key=lambda a: a["index"])]
                error = max(dist(h[:3], g[:3]) for h, g in zip(hands, grasp))
                print("      station hand targets in teleop: the pads are %.1f mm from the grasp"
                      % (1000 * error))
                check(error < 0.003, "hand targets from the station move the hands (teleop)")
            d.find_element(By.CSS_SELECTOR, 'button[data-mode="%s"]' % mode).click()
            end = time.time() + 5
            while time.time() < end and stats()["mode"] != mode:
                time.sleep(0.1)
            check(stats()["mode"] == mode, "clicking '%s' switches the firmware (telemetry)" % mode)
            check(d.find_element(By.ID, "verdict").text == "accepted",
                  "the page shows the controller's verdict")
        time.sleep(1.0)
        png = drive_checks(d, mon, tmp)
        reengage_checks(d, url, mon)
        art = os.environ.get("BIMANUAL_TEST_ARTEFACTS")
        if art:  # the page at the shoulder limit, as the README shows it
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
                                       "--dds", "--domain", a.domain, "--duration", "300",
                                       "--haptic", "dds",
                                       # 20 missed deadlines in a row, not 5: software-rendered
                                       # Chromium shares these 2 cores, and the VM stalled the
                                       # loop for 5 cycles once (CI, 2026-12-22: a latched
                                       # missed_deadlines fault, 91 overruns, the longest cycle
                                       # 7.4 ms); the deadline fault is fault_test's subject.
                                       "--overrun-cycles", "20"],
                                      stdout=fw_log, stderr=subprocess.STDOUT))
        con = subprocess.Popen([a.console, "--scenario", a.scenario, "--domain", a.domain,
                                "--port", "0", "--duration", "290"],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        procs.append(con)
        m = read_url(con)
        print("      " + (m.group(0) if m else ""))
        if not m or m.group(1) != "http" or not re.fullmatch(r"[0-9a-f]{32}", m.group(4)):
            print(con.stdout.read())
            sys.exit("FAIL: the console printed no URL")
        url, host, port = m.group(0), m.group(2), int(m.group(3))
        time.sleep(1.0)  # DDS discovery on loopback
        http_checks(host, port)
        ws_checks(url).close()
        mon = Monitor(url)
        mon.start()
        page_checks(url, tmp, mon)
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
        if failures:  # the firmware's own account of the run (its summary, latched faults)
            log = open(os.path.join(tmp, "fw.log")).read().splitlines()
            print("".join("      fw: %s\n" % line for line in log[-16:]))
        shutil.rmtree(tmp, ignore_errors=True)
    print("FAILED: " + "; ".join(failures) if failures else "all console checks passed")
    sys.exit(1 if failures else 0)


main()
