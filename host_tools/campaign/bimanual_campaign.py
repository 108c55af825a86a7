#!/usr/bin/python3
"""bimanual_campaign: a randomized robustness campaign over one scenario (docs/campaign.md).

  bimanual_campaign SCENARIO --variants N --seed S [--jobs J] [--out DIR] [--fw PATH]
                    [--no-contrast] [--duration S]

Draws N variants of SCENARIO (object mass, size and centre of mass, true and planning friction,
shoulder limit ratios, arm model mismatch, the operator's command direction and amplitude, a
local push), runs each with bimanual_fw --fast, with SEIKO and (unless --no-contrast) without,
J runs at a time (default: every core), and writes into DIR (default ./campaign_<name>_<seed>):
  variants/    each variant's scenario and operator scripts (the seed gives the same ones)
  runs/        each run's summary JSON and output
  campaign.csv one row per variant and controller: the drawn values and the outcome
  report.md    the counts: drops while held, actuator and configured-limit breaches, faults by
               kind, refused mode switches by reason, slip distribution; with and without SEIKO
  report.png   the same as a figure
Exit status 0 when every run produced a summary, 1 otherwise, 2 on a usage error.
Needs Debian's python3-yaml and python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import random
import subprocess
import sys

import yaml

# The actuator limit is a hard bound (the drives clip); the configured one may be exceeded by
# the feedback terms within the 1 % the controller promises (issue 16).
CONFIGURED_LIMIT_SLACK = 1.01


def fail_usage(parser, message):
    parser.print_usage(sys.stderr)
    print(f"bimanual_campaign: {message}", file=sys.stderr)
    sys.exit(2)


def parse_args(argv):
    p = argparse.ArgumentParser(prog="bimanual_campaign", add_help=True)
    p.add_argument("scenario")
    p.add_argument("--variants", required=True)
    p.add_argument("--seed", required=True)
    p.add_argument("--jobs", default=str(os.cpu_count() or 1))
    p.add_argument("--out")
    p.add_argument("--fw")
    p.add_argument("--duration")
    p.add_argument("--no-contrast", action="store_true")
    flags = [a.split("=")[0] for a in argv if a.startswith("--")]
    for f in set(flags):
        if flags.count(f) > 1:
            fail_usage(p, f"{f} is given twice")
    a = p.parse_args(argv)
    a.variants = whole(p, "--variants", a.variants, 1, 100000)
    a.seed = whole(p, "--seed", a.seed, 0, 2**53)
    a.jobs = whole(p, "--jobs", a.jobs, 1, 256)
    if a.duration is not None:
        try:
            a.duration = float(a.duration)
        except ValueError:
            fail_usage(p, f"--duration: '{a.duration}' is not a number")
        if not (math.isfinite(a.duration) and 0 < a.duration <= 86400):
            fail_usage(p, f"--duration: '{a.duration}' must be in (0, 86400] s")
    if not os.path.isfile(a.scenario):
        fail_usage(p, f"{a.scenario}: no such scenario file")
    return a


def whole(parser, flag, text, lo, hi):
    try:
        v = int(text, 10)
    except ValueError:
        fail_usage(parser, f"{flag}: '{text}' is not a whole number")
    if not lo <= v <= hi:
        fail_usage(parser, f"{flag}: '{text}' must be in [{lo}, {hi}]")
    return v


def find_fw(explicit):
    if explicit:
        return explicit
    here = os.path.dirname(os.path.realpath(__file__))
    for c in (os.path.join(here, "bimanual_fw"), os.path.join(here, "..", "firmware", "bimanual_fw")):
        if os.access(c, os.X_OK):
            return os.path.normpath(c)
    sys.exit("bimanual_campaign: bimanual_fw not found next to this script; give --fw PATH")


def absolute(base_dir, path):
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(base_dir, path))


# --- drawing a variant ---------------------------------------------------------------------------


def scaled_script(text, angle, amplitude):
    """The remote operator's script with every hand displacement (pose x y z, twist vx vy vz)
    turned by `angle` about the device's z axis and scaled by `amplitude`, and every rotation
    (roll pitch yaw, wx wy wz) scaled by `amplitude`: the same motions, another direction and size."""
    out = []
    c, s = math.cos(angle), math.sin(angle)
    for line in text.splitlines():
        body, _, comment = line.partition("#")
        w = body.split()
        if len(w) >= 9 and w[1] in ("pose", "twist"):
            x, y, z, r, p, yw = (float(v) for v in w[3:9])
            x, y = c * x - s * y, s * x + c * y
            vals = [amplitude * v for v in (x, y, z, r, p, yw)]
            limit = 1.0 if w[1] == "pose" else 10.0  # the parser's bounds (docs/sim_scripts.md)
            vals[:3] = [max(-limit, min(limit, v)) for v in vals[:3]]
            w[3:9] = [f"{v:.6g}" for v in vals]
            line = " ".join(w) + (f"  #{comment}" if comment else "")
        out.append(line)
    return "\n".join(out) + "\n"


def push_script(rng, duration):
    """A local operator's push on the object: a horizontal force of up to 15 N for 1 s."""
    t0 = rng.uniform(0.3, 0.7) * duration
    f = rng.uniform(0.0, 15.0)
    a = rng.uniform(-math.pi, math.pi)
    fx, fy = f * math.cos(a), f * math.sin(a)
    return (f"# drawn by bimanual_campaign: {f:.2f} N at {math.degrees(a):.0f} deg\n0.0 off\n"
            f"{t0:.3f} force {fx:.4f} {fy:.4f} 0\n{t0 + 1.0:.3f} force {fx:.4f} {fy:.4f} 0\n"
            f"{t0 + 1.01:.3f} off\n")


def draw(base, base_dir, k, seed, duration):
    """Variant k of `base` (the scenario as a dict): the changed scenario, its scripts, and the
    drawn values for the table."""
    rng = random.Random(seed * 1000003 + k)
    s = json.loads(json.dumps(base))  # a deep copy
    obj = s.setdefault("object", {})
    size = [v * rng.uniform(0.85, 1.15) for v in obj.get("size", [0.2, 0.25, 0.2])]
    com = [rng.uniform(-0.3, 0.3) * 0.5 * e for e in size]
    mu = rng.uniform(0.5, 1.0)
    drawn = {
        "mass": obj.get("mass", 3.0) * rng.uniform(0.5, 1.5),
        "size_x": size[0], "size_y": size[1], "size_z": size[2],
        "com_x": com[0], "com_y": com[1], "com_z": com[2],
        "mu": mu,
        "planning_mu": mu * rng.uniform(0.5, 0.95),
        "shoulder_ratio": rng.uniform(0.7, 1.0),
        "mismatch": rng.uniform(0.0, 0.2),
        "command_angle": rng.uniform(-math.pi, math.pi),
        "command_amplitude": rng.uniform(0.5, 1.5),
        "push": rng.random() < 0.5,
    }
    obj.update({"size": size, "mass": drawn["mass"], "com_offset": com, "mu": mu})
    s["planning_mu"] = drawn["planning_mu"]
    s["seed"] = seed * 1000003 + k
    s["model_mismatch"] = True
    s["mismatch_fraction"] = drawn["mismatch"]
    ratio = s.setdefault("seiko", {}).get("torque_limit_ratio", [1.0] * 14)
    ratio[1] = ratio[8] = drawn["shoulder_ratio"]
    s["seiko"]["torque_limit_ratio"] = ratio
    s["system"] = absolute(base_dir, s.get("system", "../bimanual.yaml"))
    if duration is not None:
        s["duration_s"] = duration
    scripts = {}
    if "remote_operator" in s:
        with open(absolute(base_dir, s["remote_operator"])) as f:
            scripts["op"] = scaled_script(f.read(), drawn["command_angle"],
                                          drawn["command_amplitude"])
    if "local_operator" in s:
        s["local_operator"] = absolute(base_dir, s["local_operator"])
        drawn["push"] = False  # the scenario's own local operator acts
    elif drawn["push"]:
        scripts["local"] = push_script(rng, s.get("duration_s", 10.0))
    return s, scripts, drawn


def write_variant(out, name, scenario, scripts):
    d = os.path.join(out, "variants")
    path = os.path.join(d, f"{name}.yaml")
    for kind, text in scripts.items():
        script = os.path.join(d, f"{name}.{kind}")
        with open(script, "w") as f:
            f.write(text)
        scenario["remote_operator" if kind == "op" else "local_operator"] = script
    with open(path, "w") as f:
        f.write("# drawn by bimanual_campaign (docs/campaign.md)\n")
        yaml.safe_dump(scenario, f, sort_keys=False)
    return path


# --- running and judging -------------------------------------------------------------------------


def run(fw, scenario, summary, log, seiko):
    cmd = [fw, "--backend", "sim", "--scenario", scenario, "--fast", "--summary", summary]
    if not seiko:
        cmd.append("--no-seiko")
    with open(log, "w") as f:
        try:
            rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, timeout=1800).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
    return rc


def outcome(summary_path, rc, log_path):
    if rc != 0 or not os.path.isfile(summary_path):
        with open(log_path) as f:
            tail = f.read().strip().splitlines()[-1:] or [""]
        return {"error": f"exit {rc}: {tail[0][:200]}"}
    with open(summary_path) as f:
        s = json.load(f)
    return {
        "error": "",
        "dropped": bool(s.get("object_dropped")),
        "actuator_ratio": s.get("max_torque_ratio", 0.0),
        "configured_ratio": s.get("max_configured_torque_ratio", 0.0),
        "slip": s.get("max_object_slip") or 0.0,
        "faults": [f.split(" (")[0] for f in s.get("faults", [])],
        "refused": list(s.get("refused_grasps", [])),
        "final_mode": s.get("final_mode", ""),
        "soft_cycles": s.get("seiko_soft_cycles", 0),
    }


def quantile(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))]


def count_by(rows, key):
    counts = {}
    for r in rows:
        for item in r.get(key, []):
            counts[item] = counts.get(item, 0) + 1
    return counts


def tally(rows):
    ok = [r for r in rows if not r["error"]]
    slips = [r["slip"] for r in ok]
    return {
        "runs": len(rows),
        "errors": len(rows) - len(ok),
        "dropped": sum(r["dropped"] for r in ok),
        "actuator_breaches": sum(r["actuator_ratio"] > 1.0 + 1e-9 for r in ok),
        "configured_breaches": sum(r["configured_ratio"] > CONFIGURED_LIMIT_SLACK for r in ok),
        "faulted": sum(bool(r["faults"]) for r in ok),
        "refused": sum(bool(r["refused"]) for r in ok),
        "soft": sum(r["soft_cycles"] > 0 for r in ok),
        "faults": count_by(ok, "faults"),
        "refusals": count_by(ok, "refused"),
        "slip_p50": quantile(slips, 0.5),
        "slip_p99": quantile(slips, 0.99),
        "slip_max": max(slips) if slips else float("nan"),
    }


def report_md(name, seed, n, tallies):
    lines = [f"# Campaign: {name}, {n} variants, seed {seed}", "",
             "| | " + " | ".join(tallies) + " |", "|---|" + "---|" * len(tallies)]
    rows = [("runs", "runs"), ("runs that produced no summary", "errors"),
            ("objects dropped", "dropped"), ("actuator-limit breaches", "actuator_breaches"),
            (f"configured-limit breaches (> {CONFIGURED_LIMIT_SLACK})", "configured_breaches"),
            ("runs with a fault", "faulted"), ("runs with a refused mode switch", "refused"),
            ("runs planned in part by SEIKO's soft fallback", "soft"),
            ("slip p50 [m]", "slip_p50"), ("slip p99 [m]", "slip_p99"), ("slip max [m]", "slip_max")]
    for label, key in rows:
        cells = [f"{t[key]:.4g}" if isinstance(t[key], float) else str(t[key]) for t in tallies.values()]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    for title, key in (("Faults by kind", "faults"), ("Refused mode switches by reason", "refusals")):
        lines += ["", f"## {title}", ""]
        for mode, t in tallies.items():
            for what, count in sorted(t[key].items(), key=lambda kv: -kv[1]):
                lines.append(f"- {mode}: {count} × {what}")
            if not t[key]:
                lines.append(f"- {mode}: none")
    return "\n".join(lines) + "\n"


def plot(path, name, results, tallies):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    keys = ["dropped", "actuator_breaches", "configured_breaches", "faulted", "refused", "errors"]
    width = 0.8 / max(1, len(tallies))
    for i, (mode, t) in enumerate(tallies.items()):
        ax[0].bar([k + i * width for k in range(len(keys))], [t[k] for k in keys], width, label=mode)
    ax[0].set_xticks([k + 0.4 - width / 2 for k in range(len(keys))])
    ax[0].set_xticklabels(["dropped", "actuator\nbreach", "configured\nbreach > 1.01", "faulted",
                           "refused", "no summary"], fontsize=8)
    ax[0].set_ylabel("variants")
    ax[0].legend()
    for mode, rows in results.items():
        slips = [max(r["slip"], 1e-6) for r in rows if not r["error"]]
        if slips:
            ax[1].hist(slips, bins=[10 ** (e / 4) for e in range(-24, 5)], alpha=0.6, label=mode)
        ratios = [(r["mass"], r["configured_ratio"]) for r in rows if not r["error"]]
        if ratios:
            ax[2].scatter(*zip(*ratios), s=6, alpha=0.6, label=mode)
    ax[1].set_xscale("log")
    ax[1].set_xlabel("max object slip in the hands [m]")
    ax[1].set_ylabel("variants")
    ax[1].legend()
    ax[2].axhline(CONFIGURED_LIMIT_SLACK, color="k", lw=0.8, ls="--")
    ax[2].set_xlabel("object mass [kg]")
    ax[2].set_ylabel("max delivered / configured torque")
    ax[2].legend()
    fig.suptitle(f"{name}: {sum(t['runs'] for t in tallies.values())} runs")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv):
    a = parse_args(argv)
    fw = find_fw(a.fw)
    with open(a.scenario) as f:
        base = yaml.safe_load(f)
    name = base.get("name", os.path.splitext(os.path.basename(a.scenario))[0])
    out = os.path.abspath(a.out or f"campaign_{name}_{a.seed}")
    for d in ("variants", "runs"):
        os.makedirs(os.path.join(out, d), exist_ok=True)
    base_dir = os.path.dirname(os.path.abspath(a.scenario))
    modes = {"seiko": True} if a.no_contrast else {"seiko": True, "no_seiko": False}
    jobs, drawn = [], {}
    for k in range(a.variants):
        vname = f"v{k:05d}"
        scenario, scripts, drawn[vname] = draw(base, base_dir, k, a.seed, a.duration)
        path = write_variant(out, vname, scenario, scripts)
        for mode, seiko in modes.items():
            stem = os.path.join(out, "runs", f"{vname}_{mode}")
            jobs.append((vname, mode, path, stem + ".json", stem + ".txt", seiko))
    results = {mode: [] for mode in modes}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(run, fw, p, s, log, seiko): (v, m, s, log)
                   for v, m, p, s, log, seiko in jobs}
        for fut in concurrent.futures.as_completed(futures):
            v, m, s, log = futures[fut]
            row = {"variant": v, "controller": m, **drawn[v], **outcome(s, fut.result(), log)}
            results[m].append(row)
    for rows in results.values():
        rows.sort(key=lambda r: r["variant"])
    write_outputs(out, name, a, results)
    errors = sum(1 for rows in results.values() for r in rows if r["error"])
    return 0 if errors == 0 else 1


def write_outputs(out, name, a, results):
    tallies = {m: tally(rows) for m, rows in results.items()}
    fields = ["variant", "controller", "mass", "size_x", "size_y", "size_z", "com_x", "com_y",
              "com_z", "mu", "planning_mu", "shoulder_ratio", "mismatch", "command_angle",
              "command_amplitude", "push", "error", "dropped", "actuator_ratio",
              "configured_ratio", "slip", "faults", "refused", "final_mode", "soft_cycles"]
    with open(os.path.join(out, "campaign.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for rows in results.values():
            for r in rows:
                w.writerow({**r, "faults": ";".join(r.get("faults", [])),
                            "refused": ";".join(r.get("refused", []))})
    text = report_md(name, a.seed, a.variants, tallies)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(text)
    plot(os.path.join(out, "report.png"), name, results, tallies)
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(tallies, f, indent=1)
    sys.stdout.write(text)
    print(f"bimanual_campaign: wrote {out}/report.md, report.png, campaign.csv")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
