"""The URL bimanual_console prints (scheme, address, port and its token) and its page's WebSocket:
the one copy for the tests and benchmarks that talk to the console."""
import re

URL = re.compile(r"(https?)://([0-9.]+):(\d+)/\?token=([A-Za-z0-9._~-]+)")


def read_url(con, lines=50):
    """The first URL the console process `con` prints (its other lines, such as DDS warnings,
    are echoed); a match with groups scheme, host, port, token, or None."""
    for _ in range(lines):
        line = con.stdout.readline()
        m = URL.search(line)
        if m or not line:
            return m
        print("      console: " + line.rstrip())
    return None


def ws_url(url):
    """The page's WebSocket for a console URL, with its token (ws:// or wss://)."""
    base, token = url.split("?token=")
    return re.sub(r"^http", "ws", base) + "ws?token=" + token
