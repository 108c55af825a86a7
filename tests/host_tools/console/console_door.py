#!/usr/bin/python3
"""The console's door, as a browser meets it (bimanual_console alone, on loopback; no firmware
needed: what is sent goes out on DDS either way). Checks:
  - the page's files are public, but a WebSocket without the console's token, or with a wrong
    one, is refused (401) before it sees any telemetry or can send anything;
  - with the token: the scene and frames; the first page that asks controls and its commands go
    out; a second page watches (frames) but its commands, device states and requests for control
    are refused ("watching"); when the first page closes, control is free and the second may take
    it;
  - --credential-file: a file others may read is refused; a private one is the token;
  - beyond loopback (an address on a veth pair the test makes in its private namespace): without
    TLS the console refuses to start; with --tls-cert/--tls-key it serves HTTPS and WSS only (a
    client that trusts the certificate gets the page and, with the token, the scene; plain HTTP
    gets nothing; no token is still 401); a key that is not the certificate's stops it.
usage: console_door.py --console CONSOLE --scenario FILE --domain N
Everything it writes is in one temporary directory, removed at the end. Run inside netns_run.sh."""
import argparse, http.client, json, os, shutil, ssl, subprocess, sys, tempfile, time
import websocket  # Debian python3-websocket

sys.dont_write_bytecode = True  # no __pycache__ in the source tree: tests write only in their tmp
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from console_url import read_url  # noqa: E402  (tests/support: the one copy)
from checks import check, failures  # noqa: E402


def start(a, *extra, scheme="http"):
    con = subprocess.Popen([a.console, "--scenario", a.scenario, "--domain", a.domain, "--port",
                            "0", "--duration", "60"] + list(extra),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    m = read_url(con)
    if not m or m.group(1) != scheme:
        con.kill()
        sys.exit("FAIL: the console printed no %s URL with a token: %s%s"
                 % (scheme, m.group(0) if m else "", con.stdout.read()))
    return con, m.group(2), int(m.group(3)), m.group(4)


def ws(host, port, token):
    return websocket.create_connection("ws://%s:%d/ws%s" % (host, port, token), timeout=5)


def refused_upgrade(host, port, query):
    try:
        ws(host, port, query).close()
        return None
    except websocket.WebSocketBadStatusException as e:
        return e.status_code


def messages(c, seconds, until=None):
    out, end = [], time.time() + seconds
    while time.time() < end:
        c.settimeout(max(0.05, end - time.time()))
        try:
            m = json.loads(c.recv())
        except websocket.WebSocketTimeoutException:
            break
        out.append(m)
        if until and until(m):
            break
    return out


def control_of(ms):
    states = [m["state"] for m in ms if m["type"] == "control"]
    return states[-1] if states else None


def door_checks(a):
    con, host, port, token = start(a)
    try:
        print("      token: %d hex digits" % len(token))
        check(len(token) == 32, "a new 128-bit token at each start, in the URL printed")
        h = http.client.HTTPConnection(host, port, timeout=5)
        h.request("GET", "/")
        check(h.getresponse().status == 200, "the page's files are public (they hold no data)")
        check(refused_upgrade(host, port, "") == 401, "a WebSocket without the token: 401")
        check(refused_upgrade(host, port, "?token=" + "0" * 32) == 401,
              "a WebSocket with a wrong token: 401")
        check(refused_upgrade(host, port, "?token=" + token[:-1]) == 401,
              "a WebSocket with a token one digit short: 401")
        first = ws(host, port, "?token=" + token)
        ms = messages(first, 1.0)
        check(ms and ms[0]["type"] == "scene", "with the token: the scene first")
        check(control_of(ms) == "free" and any(m["type"] == "frame" for m in ms),
              "then frames, and nobody controls yet")
        first.send(json.dumps({"op": "control"}))
        check(control_of(messages(first, 1.0, lambda m: m["type"] == "control")) == "yours",
              "the first page that asks controls")
        second = ws(host, port, "?token=" + token)
        ms = messages(second, 1.0)
        check(control_of(ms) == "watching" and any(m["type"] == "frame" for m in ms),
              "a second page watches: frames, control 'watching'")
        tries = [{"op": "mode", "mode": "teleop", "id": "w1"}, {"op": "control"},
                 {"op": "device", "hand": "right", "position": [0, 0, 0],
                  "orientation": [1, 0, 0, 0], "velocity": [0, 0, 0],
                  "angular_velocity": [0, 0, 0], "clutch": False}]
        for t in tries:
            second.send(json.dumps(t))
        kinds = [m.get("kind") for m in messages(second, 1.0) if m["type"] == "refused"]
        check(kinds == ["watching"] * 3, "its command, request for control and device state are "
                                         "refused as 'watching': %s" % kinds)
        first.send(json.dumps({"op": "mode", "mode": "teleop", "id": "c1"}))
        sent = [m for m in messages(first, 1.0, lambda m: m["type"] == "sent") if
                m["type"] == "sent"]
        check(len(sent) == 1, "the controlling page's command goes out")
        first.close()
        check(control_of(messages(second, 2.0, lambda m: m["type"] == "control")) == "free",
              "the controlling page closes: control is free")
        second.send(json.dumps({"op": "control"}))
        check(control_of(messages(second, 1.0, lambda m: m["type"] == "control")) == "yours",
              "and the watching page may take it")
        second.close()
    finally:
        con.kill()
        con.wait()


def credential_checks(a, tmp):
    path = os.path.join(tmp, "credential")
    open(path, "w").write("operator-station-7f3a9c\n")
    os.chmod(path, 0o644)
    r = subprocess.run([a.console, "--scenario", a.scenario, "--credential-file", path],
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 2 and "group or others may read it" in r.stderr,
          "a credential file others may read is refused: %s" % r.stderr.strip()[:90])
    os.chmod(path, 0o600)
    con, host, port, token = start(a, "--credential-file", path)
    try:
        check(token == "operator-station-7f3a9c", "a private credential file is the token")
        c = ws(host, port, "?token=operator-station-7f3a9c")
        check(messages(c, 1.0)[0]["type"] == "scene", "and opens the door")
        c.close()
    finally:
        con.kill()
        con.wait()


def tls_checks(a, tmp):
    """An address beyond loopback: one end of a veth pair in this private namespace."""
    subprocess.run(["ip", "link", "add", "cdoor0", "type", "veth", "peer", "name", "cdoor1"],
                   check=True)
    subprocess.run(["ip", "addr", "add", "10.232.0.1/24", "dev", "cdoor0"], check=True)
    for dev in ("cdoor0", "cdoor1"):
        subprocess.run(["ip", "link", "set", dev, "up"], check=True)
    r = subprocess.run([a.console, "--scenario", a.scenario, "--bind", "10.232.0.1"],
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 2 and "beyond loopback the console serves TLS only" in r.stderr,
          "beyond loopback without TLS the console does not start: %s" % r.stderr.strip()[:100])
    cert, key, other = (os.path.join(tmp, n) for n in ("cert.pem", "key.pem", "other_key.pem"))
    subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt",
                    "ec_paramgen_curve:prime256v1", "-nodes", "-keyout", key, "-out", cert,
                    "-days", "2", "-subj", "/CN=operator console", "-addext",
                    "subjectAltName=IP:10.232.0.1"], check=True, capture_output=True)
    subprocess.run(["openssl", "ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out",
                    other], check=True)
    r = subprocess.run([a.console, "--scenario", a.scenario, "--bind", "10.232.0.1",
                        "--tls-cert", cert, "--tls-key", other], capture_output=True, text=True,
                       timeout=30)
    check(r.returncode == 1 and "not the key of the certificate" in r.stderr,
          "a TLS key that is not the certificate's stops the console: %s" % r.stderr.strip()[:90])
    con, host, port, token = start(a, "--bind", "10.232.0.1", "--tls-cert", cert, "--tls-key",
                                   key, scheme="https")
    try:
        trust = ssl.create_default_context(cafile=cert)
        h = http.client.HTTPSConnection(host, port, timeout=5, context=trust)
        h.request("GET", "/")
        check(h.getresponse().status == 200, "HTTPS serves the page to a client that trusts it")
        try:
            p = http.client.HTTPConnection(host, port, timeout=5)
            p.request("GET", "/")
            status = p.getresponse().status
        except Exception:
            status = None
        check(status is None, "plain HTTP on the TLS port gets nothing (got %s)" % status)
        opt = {"ca_certs": cert}
        url = "wss://%s:%d/ws" % (host, port)
        origin = "https://%s:%d" % (host, port)  # as a browser sends it for the page
        c = websocket.create_connection(url + "?token=" + token, timeout=5, sslopt=opt,
                                        origin=origin)
        check(json.loads(c.recv())["type"] == "scene", "WSS with the token: the scene")
        c.close()
        try:
            websocket.create_connection(url, timeout=5, sslopt=opt, origin=origin).close()
            code = None
        except websocket.WebSocketBadStatusException as e:
            code = e.status_code
        check(code == 401, "WSS without the token: 401")
    finally:
        con.kill()
        con.wait()


def main():
    ap = argparse.ArgumentParser()
    for k in ["--console", "--scenario", "--domain"]:
        ap.add_argument(k, required=True)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="console_door.")
    try:
        door_checks(a)
        credential_checks(a, tmp)
        tls_checks(a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
