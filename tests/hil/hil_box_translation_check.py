#!/usr/bin/python3
"""Checks a HIL box-translation run (tests/hil/hil_box_translation.sh) against the sim backend.

  hil_box_translation_check.py SIM.json CAN.json EMULATOR.json SECONDS

Exit 0: every assertion holds. 1: an assertion failed. 3: the run latched a missing-frame fault
although no frame was lost or damaged (late answers: a guest stall); the caller repeats it.
"""
import json
import math
import sys

# Tolerances against the sim backend (same scenario, seed and controller; differences: the CAN
# drives do not compensate gravity (the controller adds G(q)), fixed-point quantisation, no
# tau_ext_hat on the bus, late answers in the guest).
SHOULDER_RATIO_TOL = 0.05  # absolute, on max |tau_2| / configured limit
FINAL_POSITION_TOL = 0.02  # m, final box CoM, CAN vs sim
MAX_SLIP = 0.01  # m, relative to the left hand


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"[hil box] FAIL: cannot read {path}: {e}")
        sys.exit(1)


def main():
    sim, can, emu = (load(p) for p in sys.argv[1:4])
    seconds = float(sys.argv[4])
    cycles = round(seconds * 1000)
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    links = can.get("can", [])
    lost = sum(l["lost"] for l in links)
    damaged = sum(l["corrupt"] + l["duplicates"] + l["out_of_order"] for l in links)
    late = {l["device"]: l["late"] for l in links}
    devices = emu["devices"]
    cmd_lost = sum(d["commands_lost"] for d in devices)
    cmd_bad = sum(d["commands_rejected"] + d["commands_out_of_order"] for d in devices)
    p_can, p_sim = emu["final_object_position"], sim["final_object_position"]
    dp = math.dist(p_can, p_sim)

    print(f"[hil box] frames: host sent {sum(l['commands_sent'] for l in links)} commands, "
          f"received {sum(l['frames_accepted'] for l in links)} state frames "
          f"({sum(l['states_received'] for l in links)} state samples); lost {lost} state, "
          f"{cmd_lost} command; corrupt/dup/out-of-order {damaged} state, {cmd_bad} command; "
          f"late (answer after the next read) {late}")
    print(f"[hil box] loop in the guest: {can['cycles']} cycles, cycle time p50/p99/max "
          f"{can['cycle_time_us']['p50']:.0f}/{can['cycle_time_us']['p99']:.0f}/"
          f"{can['cycle_time_us']['max']:.0f} us, overruns {can['overruns']}, "
          f"allocations after init {can['allocations_after_init']}")
    print(f"[hil box] box: CAN {'DROPPED' if emu['object_dropped'] else 'held'} at "
          f"({p_can[0]:.4f}, {p_can[1]:.4f}, {p_can[2]:.4f}), slip {1e3 * emu['max_object_slip']:.2f} mm; "
          f"sim {'DROPPED' if sim['object_dropped'] else 'held'} at "
          f"({p_sim[0]:.4f}, {p_sim[1]:.4f}, {p_sim[2]:.4f}), slip {1e3 * sim['max_object_slip']:.2f} mm; "
          f"|difference| {1e3 * dp:.2f} mm")
    print(f"[hil box] torque: max |tau|/limit CAN {can['max_torque_ratio']:.4f} sim "
          f"{sim['max_torque_ratio']:.4f}; shoulder vs configured limit CAN "
          f"{can['max_shoulder_torque_ratio']:.4f} sim {sim['max_shoulder_torque_ratio']:.4f}; "
          f"faults {can['faults']}, final mode {can['final_mode']}")

    missing_fault = any("missing" in l["fault_reason"] for l in links) or any(
        f.startswith("stale") for f in can["faults"])
    if can["faults"] and missing_fault and lost == 0 and damaged == 0 and cmd_lost == 0:
        print("[hil box] missing-frame fault with no frame lost or damaged: guest stall")
        return 3

    # The sim reference itself shows the expected outcome.
    check(not sim["object_dropped"] and sim["faults"] == [], "sim reference: box held, no fault")
    # Over CAN: the same outcome.
    check(can["faults"] == [] and can["final_mode"] == "bimanual",
          f"no fault, still bimanual (faults {can['faults']}, mode {can['final_mode']})")
    check(can["cycles"] == cycles, f"{cycles} cycles (got {can['cycles']})")
    check(emu["world_healthy"] and not emu["object_dropped"], "box held (emulator's world truth)")
    check(emu["max_object_slip"] < MAX_SLIP, f"slip < {MAX_SLIP} m (got {emu['max_object_slip']})")
    check(can["max_torque_ratio"] <= 1.0, f"max torque ratio <= 1 (got {can['max_torque_ratio']})")
    check(abs(can["max_shoulder_torque_ratio"] - sim["max_shoulder_torque_ratio"])
          <= SHOULDER_RATIO_TOL, "shoulder ratio within 0.05 of the sim backend's")
    check(dp <= FINAL_POSITION_TOL, f"final box position within {FINAL_POSITION_TOL} m of sim")
    check(can["allocations_after_init"] == 0, "no allocation in the loop")
    # No frame lost when no fault is injected, every command answered, lockstep kept.
    check(len(links) == 4, "four CAN links reported")
    for l in links:
        check(l["lost"] == 0 and l["corrupt"] == 0 and l["duplicates"] == 0 and
              l["out_of_order"] == 0 and l["faults_latched"] == 0 and l["tx_failures"] == 0,
              f"{l['device']}: no frame lost/corrupt/duplicate/out of order, no fault ({l})")
        # start()'s idle command + one per cycle; every answer but the last cycle's is read.
        check(l["commands_sent"] == cycles + 1 and l["states_received"] == cycles,
              f"{l['device']}: {cycles + 1} commands, {cycles} states ({l['commands_sent']}, "
              f"{l['states_received']})")
    for d in devices:
        check(d["commands_accepted"] == cycles + 1 and d["commands_lost"] == 0 and
              d["commands_rejected"] == 0 and d["commands_out_of_order"] == 0 and
              d["states_sent"] == d["commands_accepted"] and d["tx_failures"] == 0,
              f"emulator {d['device']}: every command accepted and answered ({d})")
    check(emu["world_steps"] == cycles and emu["early_steps"] == 0,
          f"one world step per cycle in lockstep ({emu['world_steps']}, early {emu['early_steps']})")

    for f in failures:
        print(f"[hil box] FAIL: {f}")
    if not failures:
        print("[hil box] PASS: same outcome as the sim backend, no frame lost")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
