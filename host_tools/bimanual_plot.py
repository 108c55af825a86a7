#!/usr/bin/python3
"""bimanual_plot: CSV files written by bimanual_record (or bimanual_fw --csv) -> PNG plots.

  bimanual_plot CSV_DIR [--out DIR]

Writes, for the files present in CSV_DIR (columns: docs/telemetry.md):
  object_pose.png     object_state.csv: commanded vs adapted object position (x, y, z) and the
                      rotation angle between commanded and adapted orientation, over time
  joint_torques.png   arm_state.csv: commanded and measured torque of every joint of both arms
                      against +/- its limit
  contact_forces.png  object_state.csv: per hand, the tangential contact force against the
                      friction bound mu * f_normal, and the normal force
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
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


def plot_object(rows, out):
    t = times(rows)
    fig, axes = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    for ax, axis in zip(axes[:3], "xyz"):
        ax.plot(t, column(rows, "p_cmd_" + axis), label="commanded")
        ax.plot(t, column(rows, "p_adapted_" + axis), "--", label="adapted (SEIKO)")
        ax.set_ylabel(axis + " [m]")
        ax.grid(True)
    axes[0].legend(loc="best")
    angle = []
    for r in rows:
        qc = [float(r["q_cmd_" + k]) for k in "wxyz"]
        qa = [float(r["q_adapted_" + k]) for k in "wxyz"]
        dot = min(1.0, abs(sum(a * b for a, b in zip(qc, qa))))
        angle.append(math.degrees(2.0 * math.acos(dot)))
    axes[3].plot(t, angle)
    axes[3].set_ylabel("rotation cmd->adapted [deg]")
    axes[3].set_xlabel("time [s]")
    axes[3].grid(True)
    fig.suptitle("Object pose in W: commanded vs adapted")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_torques(rows, out):
    fig, axes = plt.subplots(7, 2, figsize=(12, 14), sharex=True)
    for arm, name in ((0, "left"), (1, "right")):
        arm_rows = [r for r in rows if int(r["arm"]) == arm]
        t = times(arm_rows)
        for j in range(7):
            ax = axes[j][arm]
            limit = column(arm_rows, "tau_limit%d" % j)
            ax.plot(t, column(arm_rows, "tau_commanded%d" % j), label="commanded")
            ax.plot(t, column(arm_rows, "tau_measured%d" % j), alpha=0.6, label="measured")
            ax.plot(t, limit, "r--", linewidth=0.8, label="limit")
            ax.plot(t, [-v for v in limit], "r--", linewidth=0.8)
            ax.set_ylabel("%s j%d [N m]" % (name, j + 1))
            ax.grid(True)
        axes[6][arm].set_xlabel("time [s]")
    axes[0][0].legend(loc="best", fontsize="small")
    fig.suptitle("Joint torques against their limits")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_contacts(rows, out):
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
    fig.suptitle("Contact forces (hand contact frame) against the friction bound")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv_dir", help="directory with bimanual_record CSV files")
    parser.add_argument("--out", help="output directory (default: CSV_DIR)")
    args = parser.parse_args(argv)
    out_dir = args.out or args.csv_dir
    os.makedirs(out_dir, exist_ok=True)
    written = []
    obj = os.path.join(args.csv_dir, "object_state.csv")
    arm = os.path.join(args.csv_dir, "arm_state.csv")
    if os.path.exists(obj):
        rows = read_csv(obj)
        if rows:
            plot_object(rows, os.path.join(out_dir, "object_pose.png"))
            plot_contacts(rows, os.path.join(out_dir, "contact_forces.png"))
            written += ["object_pose.png", "contact_forces.png"]
    if os.path.exists(arm):
        rows = read_csv(arm)
        if rows:
            plot_torques(rows, os.path.join(out_dir, "joint_torques.png"))
            written.append("joint_torques.png")
    if not written:
        print("bimanual_plot: no object_state.csv or arm_state.csv with data in %s" % args.csv_dir,
              file=sys.stderr)
        return 1
    for name in written:
        print(os.path.join(out_dir, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
