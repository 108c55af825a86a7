#!/usr/bin/python3
"""test_bimanual_campaign: bimanual_campaign on 20 variants of a scenario, with and without SEIKO:
every run gives a summary, the table, the figure and the CSV hold all 40 runs; the same seed draws
the same variant; bad flags are usage errors naming the flag. Works in its own temporary
directory, removed afterwards."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def campaign(tool, scenario, out, *args):
    cmd = ["/usr/bin/python3", tool, scenario, "--out", out, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=800)


def main(tool, scenario):
    tmp = tempfile.mkdtemp(prefix="bimanual_campaign_test_")
    try:
        out = os.path.join(tmp, "c20")
        r = campaign(tool, scenario, out, "--variants", "20", "--seed", "7", "--jobs", "2")
        check(r.returncode == 0, f"20 variants: exit 0 (got {r.returncode}: {r.stderr[-300:]})")
        with open(os.path.join(out, "report.json")) as f:
            t = json.load(f)
        for mode in ("seiko", "no_seiko"):
            check(t[mode]["runs"] == 20 and t[mode]["errors"] == 0,
                  f"{mode}: 20 runs, each with a summary ({t[mode]['runs']}, {t[mode]['errors']})")
            check(t[mode]["actuator_breaches"] == 0, f"{mode}: no actuator-limit breach")
        with open(os.path.join(out, "campaign.csv")) as f:
            rows = list(csv.DictReader(f))
        check(len(rows) == 40, f"campaign.csv has 40 rows ({len(rows)})")
        with open(os.path.join(out, "report.png"), "rb") as f:
            check(f.read(8) == PNG_MAGIC, "report.png is a PNG")
        with open(os.path.join(out, "report.md")) as f:
            check("objects dropped" in f.read(), "report.md has the table")
        again = os.path.join(tmp, "c1")
        r = campaign(tool, scenario, again, "--variants", "1", "--seed", "7", "--no-contrast")
        check(r.returncode == 0, "one variant again: exit 0")
        for name in ("v00000.yaml", "v00000.op"):
            with open(os.path.join(out, "variants", name)) as a, \
                    open(os.path.join(again, "variants", name)) as b:
                # The scenario names its scripts by their paths, which differ by the folder.
                check(a.read().replace(out, "OUT") == b.read().replace(again, "OUT"),
                      f"the same seed draws the same variant ({name})")
        for args, says in ((["--variants", "0", "--seed", "1"], "--variants: '0' must be in"),
                           (["--variants", "2", "--seed", "1", "--seed", "2"], "--seed is given twice"),
                           (["--variants", "x", "--seed", "1"], "--variants: 'x' is not a whole number")):
            r = campaign(tool, scenario, os.path.join(tmp, "bad"), *args)
            check(r.returncode == 2 and says in r.stderr, f"{' '.join(args)}: exit 2, '{says}'")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
