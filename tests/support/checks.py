"""The verdict lines of the process tests: check() prints "ok    what" or "FAIL  what" and keeps
the failures (one list per test process, `failures`, which the script reads for its exit status)."""

failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what, flush=True)
    if not ok:
        failures.append(what)
