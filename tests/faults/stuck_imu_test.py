#!/usr/bin/env python3
"""Fault test, closed loop: the IMU hangs mid-trot (the sim's imu_stuck_at: from t = 4 s the
AHRS quaternion, gyro and accelerometer repeat their last reading bit for bit, the encoders
and foot sensors go on), against the real sim, service and mission runner (lock-step, DDS
loopback, the default sensors source).

  stuck_imu_test.py --build BUILD

Asserted: the service's border names it (fault_counters.rejections.stuck_sensor, an
'invalid_state' fault with rejection 'stuck_sensor'), within stuck_imu_samples (50) +
max_held_samples (25) samples and a margin (0.2 s) the controller damps and stays damped
(it never walks on a frozen attitude), the trunk is not tipped over (it sinks: |roll| and
|pitch| below 30 deg to the end), the service keeps answering every state, the sim missed
no command and the mission runs to its end. Prints the figures it checked.
"""
import argparse
import csv
import math
import os
import sys

from fault_run import answer_failures, read_summary, report, run_demo

STUCK_AT = 4.0
# 50 identical readings (stuck_imu_samples) + 25 held (max_held_samples) at 2 ms, + margin.
DAMPED_BY = STUCK_AT + (50 + 25) * 0.002 + 0.2


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    a = p.parse_args()
    build = os.path.abspath(a.build)
    out = os.path.join(build, "faults", "stuck_imu")
    os.makedirs(out, exist_ok=True)
    sim_config = os.path.join(out, "sim.yaml")
    with open(sim_config, "w") as f:
        f.write(f"imu_stuck_at: {STUCK_AT}\n")
    demo = run_demo(build, out, "--sim-config", sim_config, "--estimation", "sensors")
    s = read_summary(out, demo)
    if s is None:
        return 1
    with open(os.path.join(out, "log.csv")) as f:
        rows = list(csv.DictReader(f))
    counters, run = s.get("fault_counters", {}), s.get("run", {})
    stuck = counters.get("rejections", {}).get("stuck_sensor", 0)
    faults = [(f.get("fault"), f.get("rejection"), f.get("t")) for f in s.get("faults", [])]
    after = [r for r in rows if float(r["t"]) >= DAMPED_BY]
    before = [r for r in rows if 3.0 <= float(r["t"]) < STUCK_AT]
    first_damp = next((float(r["t"]) for r in rows if float(r["t"]) >= STUCK_AT and r["ctrl_state"] == "damp"), None)
    not_damped = sum(1 for r in after if r["ctrl_state"] != "damp")
    tilt = max((max(abs(float(r["roll_deg"])), abs(float(r["pitch_deg"]))) for r in rows
                if float(r["t"]) >= STUCK_AT), default=math.nan)
    print(f"stuck IMU from t={STUCK_AT}: rejections {counters.get('rejections')}, faults {faults[:3]}, "
          f"walking before: {sorted({r['ctrl_state'] for r in before})}, first damp at t={first_damp}, "
          f"rows not damped after t={DAMPED_BY:.2f}: {not_damped} of {len(after)}, max tilt after "
          f"{tilt:.1f} deg, outcome {s.get('outcome')}, rows without answer "
          f"{run.get('states_unanswered_in_log')}, missed commands {s.get('missed_commands')}")
    failures = []
    if {r["ctrl_state"] for r in before} != {"locomotion"}:
        failures.append("the robot was not walking before the fault")
    if stuck < 1:
        failures.append("no stuck_sensor rejection")
    if not any(f == "invalid_state" and why == "stuck_sensor" for f, why, _ in faults):
        failures.append("no invalid_state fault with rejection stuck_sensor")
    if first_damp is None or first_damp > DAMPED_BY:
        failures.append(f"not damped by t={DAMPED_BY:.2f} (first damp {first_damp})")
    if not after or not_damped:
        failures.append(f"{not_damped} rows after t={DAMPED_BY:.2f} not damped")
    if not tilt < 30.0:
        failures.append(f"tipped over: {tilt:.1f} deg")
    if s.get("outcome") != "completed":
        failures.append(f"outcome {s.get('outcome')}")
    return report(failures + answer_failures(s), demo)


if __name__ == "__main__":
    sys.exit(main())
