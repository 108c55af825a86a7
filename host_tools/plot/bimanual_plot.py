#!/usr/bin/python3
"""bimanual_plot: CSV files written by bimanual_record (or bimanual_fw --csv) -> PNG plots.

  bimanual_plot CSV_DIR [--out DIR] [--summary SUMMARY.json]
                [--compare OTHER_CSV_DIR [--labels A,B] [--other-summary OTHER.json]
                 [--compare-only]]

Writes, for the files present in CSV_DIR (columns: docs/telemetry.md):
  object_pose.png     object_state.csv: commanded vs adapted object position (x, y, z), their
                      rotation (rotation vector, W axes) since the switch to bimanual mode, and the
                      angle between commanded and adapted orientation, over time
  joint_torques.png   arm_state.csv: commanded and measured (delivered) torque of every joint of
                      both arms against +/- its actuator limit and, with --summary (bimanual_fw's
                      summary JSON, its torque_limit_ratio), the configured limit SEIKO plans within
  contact_forces.png  object_state.csv: per hand, the tangential contact force against the
                      friction bound mu * f_normal, and the normal force
With --compare (e.g. the same scenario run with --no-seiko):
  compare.png         both runs: shoulder (joint 2) torque / configured limit of both arms, and the
                      commanded and adapted object position and rotation
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    return rows


def column(rows, name):
    return [float(r[name]) for r in rows]


def times(rows):
    if not rows:
        return []
    t0 = float(rows[0]["stamp_ns"])
    return [(float(r["stamp_ns"]) - t0) * 1e-9 for r in rows]


BIMANUAL = "3"  # telemetry Mode::kBimanual


def quat(r, prefix):
    return [float(r[prefix + k]) for k in "wxyz"]


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return [aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw]


def rotation_vector(q):
    w, x, y, z = q
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return [0.0, 0.0, 0.0]
    angle = 2.0 * math.atan2(s, w)
    return [angle * v / s for v in (x, y, z)]


def rotations_since_bimanual(rows, prefix):
    """Rotation vectors (deg, W axes) of R * R0^T, R0 at the first bimanual sample."""
    start = next((r for r in rows if r["mode"] == BIMANUAL), rows[0])
    w0, x0, y0, z0 = quat(start, prefix)
    inv0 = [w0, -x0, -y0, -z0]
    return [[math.degrees(v) for v in rotation_vector(quat_mul(quat(r, prefix), inv0))]
            for r in rows]


def plot_object(rows, out, title=""):
    t = times(rows)
    fig, axes = plt.subplots(5, 1, figsize=(10, 12), sharex=True)
    for ax, axis in zip(axes[:3], "xyz"):
        ax.plot(t, column(rows, "p_cmd_" + axis), label="commanded")
        ax.plot(t, column(rows, "p_adapted_" + axis), "--", label="adapted (SEIKO)")
        ax.set_ylabel(axis + " [m]")
        ax.grid(True)
    axes[0].legend(loc="best")
    rot_cmd = rotations_since_bimanual(rows, "q_cmd_")
    rot_ad = rotations_since_bimanual(rows, "q_adapted_")
    for k, (axis, colour) in enumerate(zip("xyz", ("C0", "C1", "C2"))):
        axes[3].plot(t, [v[k] for v in rot_cmd], colour, label="about %s, commanded" % axis)
        axes[3].plot(t, [v[k] for v in rot_ad], colour + "--", label="about %s, adapted" % axis)
    axes[3].set_ylabel("rotation since\nbimanual [deg]")
    axes[3].legend(loc="best", fontsize="small", ncol=3)
    axes[3].grid(True)
    angle = []
    for r in rows:
        qc = [float(r["q_cmd_" + k]) for k in "wxyz"]
        qa = [float(r["q_adapted_" + k]) for k in "wxyz"]
        dot = min(1.0, abs(sum(a * b for a, b in zip(qc, qa))))
        angle.append(math.degrees(2.0 * math.acos(dot)))
    axes[4].plot(t, angle)
    axes[4].set_ylabel("angle cmd->adapted [deg]")
    axes[4].set_xlabel("time [s]")
    axes[4].grid(True)
    fig.suptitle("Object pose in W: commanded vs adapted" + title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_torques(rows, out, ratio=None, title=""):
    fig, axes = plt.subplots(7, 2, figsize=(12, 14), sharex=True)
    for arm, name in ((0, "left"), (1, "right")):
        arm_rows = [r for r in rows if int(r["arm"]) == arm]
        t = times(arm_rows)
        for j in range(7):
            ax = axes[j][arm]
            limit = column(arm_rows, "tau_limit%d" % j)
            ax.plot(t, column(arm_rows, "tau_commanded%d" % j), label="commanded (w/o FCI gravity)")
            ax.plot(t, column(arm_rows, "tau_measured%d" % j), alpha=0.6, label="delivered")
            ax.plot(t, limit, "r--", linewidth=0.8, label="limit")
            ax.plot(t, [-v for v in limit], "r--", linewidth=0.8)
            if ratio is not None and ratio[7 * arm + j] < 1.0:
                configured = [ratio[7 * arm + j] * v for v in limit]
                ax.plot(t, configured, color="darkorange", linestyle=":", label="configured")
                ax.plot(t, [-v for v in configured], color="darkorange", linestyle=":")
            ax.set_ylabel("%s j%d [N m]" % (name, j + 1))
            ax.grid(True)
        axes[6][arm].set_xlabel("time [s]")
    j = min(range(14), key=lambda k: ratio[k]) if ratio is not None else 0
    axes[j % 7][j // 7].legend(loc="best", fontsize="small")  # one with the configured limit
    fig.suptitle("Joint torques against their limits" + title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_contacts(rows, out, title=""):
    t = times(rows)
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for col, hand in enumerate(("left", "right")):
        fx = column(rows, "wrench_%s_fx" % hand)
        fy = column(rows, "wrench_%s_fy" % hand)
        fz = column(rows, "wrench_%s_fz" % hand)
        mu = column(rows, "friction_mu")
        tangential = [math.hypot(a, b) for a, b in zip(fx, fy)]
        bound = [m * max(n, 0.0) for m, n in zip(mu, fz)]
        axes[0][col].plot(t, tangential, label="|f_tangential|")
        axes[0][col].plot(t, bound, "r--", label="mu * f_normal")
        axes[0][col].set_ylabel("%s hand [N]" % hand)
        axes[0][col].legend(loc="best", fontsize="small")
        axes[0][col].grid(True)
        axes[1][col].plot(t, fz, label="f_normal")
        axes[1][col].set_ylabel("%s normal [N]" % hand)
        axes[1][col].set_xlabel("time [s]")
        axes[1][col].grid(True)
    fig.suptitle("Contact forces (hand contact frame) against the friction bound" + title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def shoulder_ratio(arm_rows, ratio):
    """|delivered shoulder torque| / configured limit, per arm: (t, values)."""
    series = []
    for arm in (0, 1):
        rows = [r for r in arm_rows if int(r["arm"]) == arm]
        r = ratio[7 * arm + 1] if ratio is not None else 1.0
        series.append((times(rows), [abs(float(x["tau_measured1"])) / (r * float(x["tau_limit1"]))
                                     for x in rows]))
    return series


def plot_compare(runs, out, title=""):
    """runs: [(label, object_rows, arm_rows, ratio)]"""
    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    # The object's motion from the switch to bimanual mode on (before it, the commanded pose is
    # the measured one), along the axis the first run's operator moved it most.
    since = [[r for r in obj if r["mode"] == BIMANUAL][:1] for _, obj, _, _ in runs]
    first = [obj[obj.index(s[0]):] if s else obj for (_, obj, _, _), s in zip(runs, since)]
    axis = max("xyz", key=lambda a: max(abs(float(r["p_cmd_" + a]) - float(first[0][0]["p_cmd_" + a]))
                                        for r in first[0]))
    for n, ((label, _, arm, ratio), obj) in enumerate(zip(runs, first)):
        colour = "C%d" % n
        for (t, v), hand, style in zip(shoulder_ratio(arm, ratio), ("left", "right"), ("-", "--")):
            axes[0].plot(t, v, colour + style, label="%s, %s shoulder" % (label, hand))
        start_ns = float(runs[n][1][0]["stamp_ns"])  # the run's first sample, as in times()
        t = [(float(r["stamp_ns"]) - start_ns) * 1e-9 for r in obj]
        axes[1].plot(t, column(obj, "p_cmd_" + axis), colour + ":", label="%s, commanded" % label)
        axes[1].plot(t, column(obj, "p_adapted_" + axis), colour, label="%s, adapted" % label)
        rot_cmd = rotations_since_bimanual(obj, "q_cmd_")
        rot_ad = rotations_since_bimanual(obj, "q_adapted_")
        axes[2].plot(t, [v[0] for v in rot_cmd], colour + ":", label="%s, commanded" % label)
        axes[2].plot(t, [v[0] for v in rot_ad], colour, label="%s, adapted" % label)
    axes[1].set_ylabel("object %s [m]" % axis)
    axes[0].axhline(1.0, color="r", linestyle="--", linewidth=0.8, label="configured limit")
    axes[0].set_ylabel("|shoulder torque| /\nconfigured limit")
    axes[2].set_ylabel("rotation about x\nsince bimanual [deg]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(True)
        ax.legend(loc="best", fontsize="small")
    fig.suptitle("Shoulder torques and object motion" + title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def read_summary(path):
    if not path:
        return None
    with open(path) as f:
        return json.load(f)


def title_of(summary):
    if summary is None:
        return ""
    return " (%s, SEIKO %s)" % (summary.get("scenario", "?"),
                                "on" if summary.get("seiko_enabled", True) else "off")


def ratio_of(summary):
    if summary is None or "torque_limit_ratio" not in summary:
        return None
    return [float(v) for v in summary["torque_limit_ratio"]]


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv_dir", help="directory with bimanual_record CSV files")
    parser.add_argument("--out", help="output directory (default: CSV_DIR)")
    parser.add_argument("--summary", help="bimanual_fw summary JSON of the run (configured limits)")
    parser.add_argument("--compare", help="a second run's CSV directory: writes compare.png")
    parser.add_argument("--other-summary", help="the second run's summary JSON")
    parser.add_argument("--labels", default="with SEIKO,without SEIKO",
                        help="labels of the two runs in compare.png (comma separated)")
    parser.add_argument("--compare-only", action="store_true",
                        help="with --compare, write compare.png only")
    args = parser.parse_args(argv)
    summary = read_summary(args.summary)
    title, ratio = title_of(summary), ratio_of(summary)
    out_dir = args.out or args.csv_dir
    os.makedirs(out_dir, exist_ok=True)
    written = []
    obj = os.path.join(args.csv_dir, "object_state.csv")
    arm = os.path.join(args.csv_dir, "arm_state.csv")
    if args.compare_only and not args.compare:
        print("bimanual_plot: --compare-only needs --compare", file=sys.stderr)
        return 2
    if os.path.exists(obj) and not args.compare_only:
        rows = read_csv(obj)
        if rows:
            plot_object(rows, os.path.join(out_dir, "object_pose.png"), title)
            plot_contacts(rows, os.path.join(out_dir, "contact_forces.png"), title)
            written += ["object_pose.png", "contact_forces.png"]
    if os.path.exists(arm) and not args.compare_only:
        rows = read_csv(arm)
        if rows:
            plot_torques(rows, os.path.join(out_dir, "joint_torques.png"), ratio, title)
            written.append("joint_torques.png")
    if args.compare:
        runs = []
        labels = args.labels.split(",")
        other = read_summary(args.other_summary)
        for label, d, r in zip(labels, (args.csv_dir, args.compare), (ratio, ratio_of(other))):
            o, a = os.path.join(d, "object_state.csv"), os.path.join(d, "arm_state.csv")
            if not (os.path.exists(o) and os.path.exists(a)):
                print("bimanual_plot: --compare needs object_state.csv and arm_state.csv in %s" % d,
                      file=sys.stderr)
                return 1
            runs.append((label, read_csv(o), read_csv(a), r))
        name = " (%s)" % summary["scenario"] if summary else ""
        plot_compare(runs, os.path.join(out_dir, "compare.png"), name)
        written.append("compare.png")
    if not written:
        print("bimanual_plot: no object_state.csv or arm_state.csv with data in %s" % args.csv_dir,
              file=sys.stderr)
        return 1
    for name in written:
        print(os.path.join(out_dir, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
