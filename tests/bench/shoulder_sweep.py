#!/usr/bin/python3
"""Where can the paper's shoulder limit ratio of 0.9 bind? A measurement (issue 16), not a test.

  /usr/bin/python3 tests/bench/shoulder_sweep.py [--fw build/dev/firmware/bimanual_fw]
      [--out DIR] [--jobs J]

Runs box_translation.yaml (the box pushed along +x far beyond reach) with SEIKO and every torque
limit at the actuator's (shoulder ratio 1.0, the plan 1 % under it), over box masses, the
distance between the arms' bases and the grasp height. For each run it reports the largest
shoulder torque over the actuator's limit, the joint whose limit bound the motion (the largest
delivered torque ratio), how far the box went and whether the grasp was refused. A shoulder that
never reaches 0.9 while the box moves as far as the arms reach means 0.9 cannot bind inside the
workspace for that set-up. Writes DIR/sweep.csv and prints a table (Markdown).
"""
import argparse
import concurrent.futures
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENARIO = os.path.join(ROOT, "config", "scenarios", "box_translation.yaml")
SYSTEM = os.path.join(ROOT, "config", "bimanual.yaml")

MASSES = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]  # kg
SEPARATIONS = [0.6, 0.8, 1.0]                 # m between the bases along y (shipped: 0.6)
HEIGHTS = [0.35, 0.2]                         # m, the box centre at the start (shipped: 0.35)


def variant(tmp, mass, sep, z):
    name = f"m{mass:g}_s{sep:g}_z{z:g}"
    with open(SYSTEM) as f:
        system = yaml.safe_load(f)
    system["robot"]["right_base"]["position"] = [0.0, -sep, 0.0]
    sys_path = os.path.join(tmp, f"{name}_system.yaml")
    with open(sys_path, "w") as f:
        yaml.safe_dump(rebase(system, os.path.dirname(SYSTEM)), f)
    with open(SCENARIO) as f:
        sc = yaml.safe_load(f)
    sc["name"] = name
    sc["system"] = sys_path
    sc["remote_operator"] = os.path.join(os.path.dirname(SCENARIO), sc["remote_operator"])
    sc["object"]["mass"] = mass
    sc["object"]["position"] = [0.45, -0.5 * sep, z]
    sc["seiko"]["torque_limit_ratio"] = [1.0] * 14
    path = os.path.join(tmp, f"{name}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(sc, f)
    return name, path


def rebase(node, base):
    """The system file's relative paths made absolute (the copy lives elsewhere)."""
    if isinstance(node, dict):
        return {k: rebase(v, base) for k, v in node.items()}
    if isinstance(node, str) and node and not os.path.isabs(node):
        candidate = os.path.normpath(os.path.join(base, node))
        return candidate if os.path.exists(candidate) else node
    return node


def run(fw, tmp, name, path):
    summary = os.path.join(tmp, f"{name}.json")
    out = subprocess.run([fw, "--backend", "sim", "--scenario", path, "--fast", "--summary",
                          summary], capture_output=True, text=True, timeout=1800)
    if out.returncode != 0 or not os.path.exists(summary):
        return {"name": name, "error": (out.stdout + out.stderr).strip().splitlines()[-1:]}
    with open(summary) as f:
        s = json.load(f)
    return {"name": name, "summary": s}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--fw", default=os.path.join(ROOT, "build", "dev", "firmware", "bimanual_fw"))
    p.add_argument("--out", default="shoulder_sweep")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="shoulder_sweep_")
    try:
        jobs = []
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
            for mass in MASSES:
                for sep in SEPARATIONS:
                    for z in HEIGHTS:
                        name, path = variant(tmp, mass, sep, z)
                        jobs.append((mass, sep, z, ex.submit(run, a.fw, tmp, name, path)))
            rows = [(m, s, z, j.result()) for m, s, z, j in jobs]
    finally:
        shutil.rmtree(tmp)
    table(rows, a.out)


def table(rows, out_dir):
    lines = ["| mass kg | bases m | z m | shoulder / actuator | largest joint ratio | box moved m "
             "| refused | dropped |", "|---|---|---|---|---|---|---|---|"]
    with open(os.path.join(out_dir, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mass", "separation", "z", "shoulder_ratio", "max_torque_ratio",
                    "moved_x", "refused", "dropped", "error"])
        for mass, sep, z, r in rows:
            if "error" in r:
                w.writerow([mass, sep, z, "", "", "", "", "", " ".join(r["error"])])
                lines.append(f"| {mass:g} | {sep:g} | {z:g} | error: {' '.join(r['error'])} |")
                continue
            s = r["summary"]
            moved = s["final_object_position"][0] - s["initial_object_position"][0]
            refused = "; ".join(s["refused_grasps"])
            row = [mass, sep, z, s["max_shoulder_torque_ratio"], s["max_torque_ratio"],
                   moved, refused, s["object_dropped"], ""]
            w.writerow(row)
            lines.append(f"| {mass:g} | {sep:g} | {z:g} | {row[3]:.3f} | {row[4]:.3f} | "
                         f"{moved:.3f} | {refused or '-'} | {'yes' if row[7] else 'no'} |")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
