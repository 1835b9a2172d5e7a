#!/usr/bin/env python3
"""Closed-loop test: in lock-step a mission gives the same trajectory every time.

  reproducibility_test.py --build BUILD [--mission missions/test_trot_forward.yaml] [--duration 7]

Runs the demo (sim + service + mission over DDS loopback, lock-step) twice on different
random domains and compares the robot's state in the two logs row by row, exactly: sim
time, position, attitude, velocities, foot contacts and contact forces as the sim measured
them. The MPC runs synchronously at its tick and GaitCommands carry apply_at (the mission
publishes ahead; the service applies them on the tick that reaches it), so nothing that
shapes the trajectory depends on DDS timing or on the machine's load. (Columns the mission
runner samples on its own clock — the latest ControllerStatus / FootForces at a state's
receipt, latency, solve time — are not compared.)
"""
import argparse
import csv
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STATE = ["t", "seq", "x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg", "vx", "vy", "vz", "yaw_rate"]
STATE += [f"contact_{leg}" for leg in ("FR", "FL", "RR", "RL")]
STATE += [f"normal_force_{leg}" for leg in ("FR", "FL", "RR", "RL")]


def run(build, mission, duration, out):
    cmd = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", build,
           "--mission", mission, "--duration", str(duration), "--no-plots", "--out", out]
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=600)
    path = os.path.join(out, "log.csv")
    if not os.path.isfile(path):
        sys.stderr.write(proc.stderr[-3000:])
        sys.exit(f"FAIL: demo exited {proc.returncode} without a log ({out})")
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--mission", default=os.path.join(ROOT, "missions", "test_trot_forward.yaml"))
    p.add_argument("--duration", type=float, default=7.0)
    a = p.parse_args()
    base = os.path.join(os.path.abspath(a.build), "closed_loop", "reproducibility")
    first = run(a.build, a.mission, a.duration, os.path.join(base, "run1"))
    second = run(a.build, a.mission, a.duration, os.path.join(base, "run2"))
    print(f"run 1: {len(first)} rows, run 2: {len(second)} rows")
    failures = []
    if len(first) != len(second):
        failures.append(f"different row counts {len(first)} vs {len(second)}")
    moved = abs(float(first[-1]["x"]) - float(first[0]["x"])) if first else 0.0
    if moved < 0.5:
        failures.append(f"the robot moved only {moved:.3f} m: the comparison would prove little")
    for i, (r, s) in enumerate(zip(first, second)):
        diff = [k for k in STATE if r[k] != s[k]]
        if diff:
            failures.append(f"row {i} (t = {r['t']} s) differs in {diff[:5]}: "
                            f"{[(r[k], s[k]) for k in diff[:3]]}")
            break
    print(f"final x: {first[-1]['x']} vs {second[-1]['x']} (moved {moved:.3f} m)")
    for f in failures:
        print(f"FAIL: {f}")
    if not failures:
        print(f"PASS: {len(first)} state rows identical in both runs ({len(STATE)} columns each)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
