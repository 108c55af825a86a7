#!/usr/bin/python3
"""test_bimanual_plot: writes a small CSV set in bimanual_record's column layout, runs
bimanual_plot on it and checks that the three PNGs exist and are real PNG images; the same with a
summary (configured limits) and --compare against a second run (compare.png); also checks that a
directory without data is an error."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def write_csvs(d):
    arm_cols = ["recv_ns", "cycle", "stamp_ns", "arm", "mode"]
    for name in ("q", "dq", "tau_measured", "tau_commanded", "tau_limit"):
        arm_cols += ["%s%d" % (name, j) for j in range(7)]
    arm_cols += ["clamp_mask", "clamps_total"]
    obj_cols = ["recv_ns", "cycle", "stamp_ns", "mode"]
    obj_cols += ["p_cmd_" + a for a in "xyz"] + ["q_cmd_" + a for a in "wxyz"]
    obj_cols += ["p_adapted_" + a for a in "xyz"] + ["q_adapted_" + a for a in "wxyz"]
    for hand in ("left", "right"):
        obj_cols += ["wrench_%s_%s" % (hand, c) for c in ("tx", "ty", "tz", "fx", "fy", "fz")]
    obj_cols.append("friction_mu")
    with open(os.path.join(d, "arm_state.csv"), "w") as f:
        f.write(",".join(arm_cols) + "\n")
        for c in range(50):
            for arm in (0, 1):
                vals = [c, c, c * 1000000, arm, 3]
                vals += [math.sin(c * 0.1 + j) for j in range(7)] * 2
                vals += [10 * math.sin(c * 0.1 + j) for j in range(7)] * 2
                vals += [87.0] * 4 + [12.0] * 3 + [0, 0]
                f.write(",".join(str(v) for v in vals) + "\n")
    with open(os.path.join(d, "object_state.csv"), "w") as f:
        f.write(",".join(obj_cols) + "\n")
        for c in range(50):
            vals = [c, c, c * 1000000, 3, 0.5 + 0.01 * c, 0, 0.4, 1, 0, 0, 0,
                    0.5 + 0.009 * c, 0, 0.4, 0.9999, 0.01, 0, 0]
            vals += [0, 0, 0, 1.0, 0.5, 20.0, 0, 0, 0, -1.0, -0.5, 20.0, 0.5]
            f.write(",".join(str(v) for v in vals) + "\n")


def check_pngs(out, names):
    for name in names:
        path = os.path.join(out, name)
        if not os.path.exists(path):
            print("missing plot:", path)
            return False
        with open(path, "rb") as f:
            if f.read(8) != PNG_MAGIC:
                print("not a PNG:", path)
                return False
        if os.path.getsize(path) < 10000:
            print("suspiciously small plot:", path)
            return False
    return True


def main():
    plot = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        write_csvs(d)
        out = os.path.join(d, "png")
        r = subprocess.run(["/usr/bin/python3", plot, d, "--out", out], capture_output=True,
                           text=True)
        if r.returncode != 0:
            print(r.stdout, r.stderr)
            return 1
        if not check_pngs(out, ("object_pose.png", "joint_torques.png", "contact_forces.png")):
            return 1
        # A run's summary (configured shoulder limits) and a second run to compare with.
        summary = os.path.join(d, "summary.json")
        with open(summary, "w") as f:
            json.dump({"scenario": "test", "seiko_enabled": True,
                       "torque_limit_ratio": [1, 0.75, 1, 1, 1, 1, 1] * 2}, f)
        other = os.path.join(d, "other")
        os.makedirs(other)
        for name in ("arm_state.csv", "object_state.csv"):
            shutil.copy(os.path.join(d, name), other)
        out2 = os.path.join(d, "png2")
        r = subprocess.run(["/usr/bin/python3", plot, d, "--out", out2, "--summary", summary,
                            "--compare", other, "--other-summary", summary],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout, r.stderr)
            return 1
        if not check_pngs(out2, ("object_pose.png", "joint_torques.png", "contact_forces.png",
                                 "compare.png")):
            return 1
        out3 = os.path.join(d, "png3")
        r = subprocess.run(["/usr/bin/python3", plot, d, "--out", out3, "--compare", other,
                            "--compare-only"], capture_output=True, text=True)
        if r.returncode != 0 or sorted(os.listdir(out3)) != ["compare.png"]:
            print("--compare-only must write compare.png alone:", r.stderr, os.listdir(out3))
            return 1
        empty = os.path.join(d, "empty")
        os.makedirs(empty)
        r = subprocess.run(["/usr/bin/python3", plot, empty], capture_output=True, text=True)
        if r.returncode == 0:
            print("an empty directory must be an error")
            return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
