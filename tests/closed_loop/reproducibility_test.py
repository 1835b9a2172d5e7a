#!/usr/bin/env python3
"""Closed-loop test: in lock-step a mission gives the same trajectory every time.

  reproducibility_test.py --build BUILD [--mission missions/test_trot_forward.yaml]
                          [--duration 7] [--hogs N] [--repeat K]

Runs the demo (sim + service + mission over DDS loopback, lock-step) twice on different
random domains and compares the two logs row by row, exactly: every state the sim
published must be there (as many rows as states published, none lost), and every column
must be equal except the two measured on the wall clock (MPC solve time, control
latency): the robot's state as the sim measured it, the command in force, and the
controller's answer to that state (status, forces, footholds). The MPC runs synchronously
at its tick and GaitCommands carry apply_at (the mission publishes its schedule ahead;
the service applies each on the tick that reaches it), so nothing in the log depends on
DDS timing or on the machine's load. --hogs N runs N CPU hogs beside the runs (the
machine busier than its cores); --repeat K does K pairs, all of which must pass.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

from cpu_hogs import cpu_hogs

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WALL_CLOCK = {"mpc_solve_ms", "latency_ms"}  # measured, not computed: they differ run to run


def run(build, mission, duration, out):
    cmd = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", build,
           "--mission", mission, "--duration", str(duration), "--no-plots", "--out", out]
    proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=600)
    path = os.path.join(out, "log.csv")
    if not os.path.isfile(path):
        sys.stderr.write(proc.stderr[-3000:])
        sys.exit(f"FAIL: demo exited {proc.returncode} without a log ({out})")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "summary.json")) as f:
        return rows, json.load(f)


def compare(first, second):
    """Failures (text) of two runs' (rows, summary)."""
    (a, sa), (b, sb) = first, second
    failures = []
    for name, rows, s in (("run 1", a, sa), ("run 2", b, sb)):
        run = s.get("run", {})
        if run.get("states_lost", 1) != 0 or len(rows) != run.get("states_published"):
            failures.append(f"{name}: {len(rows)} rows for {run.get('states_published')} states "
                            f"published ({run.get('states_lost')} lost)")
        if run.get("states_unanswered_in_log", 1) != 0:
            failures.append(f"{name}: {run.get('states_unanswered_in_log')} rows without "
                            "the controller's answer")
    if len(a) != len(b):
        failures.append(f"different row counts {len(a)} vs {len(b)}")
    moved = abs(float(a[-1]["x"]) - float(a[0]["x"])) if a else 0.0
    if moved < 0.5:
        failures.append(f"the robot moved only {moved:.3f} m: the comparison would prove little")
    columns = [k for k in (a[0].keys() if a else []) if k not in WALL_CLOCK]
    for i, (r, s) in enumerate(zip(a, b)):
        diff = [k for k in columns if r[k] != s[k]]
        if diff:
            failures.append(f"row {i} (t = {r['t']} s) differs in {diff[:5]}: "
                            f"{[(r[k], s[k]) for k in diff[:3]]}")
            break
    return failures, moved, len(columns)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--mission", default=os.path.join(ROOT, "missions", "test_trot_forward.yaml"))
    p.add_argument("--duration", type=float, default=7.0)
    p.add_argument("--hogs", type=int, default=0, help="CPU hogs running beside the runs")
    p.add_argument("--repeat", type=int, default=1, help="pairs of runs, each compared")
    a = p.parse_args()
    base = os.path.join(os.path.abspath(a.build), "closed_loop", "reproducibility")
    passed = 0
    with cpu_hogs(a.hogs) as hogs:
        if hogs:
            print(f"{len(hogs)} CPU hogs running (pids {hogs})")
        for k in range(a.repeat):
            first = run(a.build, a.mission, a.duration, os.path.join(base, f"pair{k}", "run1"))
            second = run(a.build, a.mission, a.duration, os.path.join(base, f"pair{k}", "run2"))
            failures, moved, ncols = compare(first, second)
            rows = len(first[0])
            print(f"pair {k + 1}/{a.repeat}: {rows} and {len(second[0])} rows for "
                  f"{first[1]['run'].get('states_published')} and "
                  f"{second[1]['run'].get('states_published')} states published; "
                  f"final x {first[0][-1]['x']} vs {second[0][-1]['x']} (moved {moved:.3f} m)")
            for f in failures:
                print(f"FAIL: {f}")
            if failures:
                break
            passed += 1
            print(f"PASS: {rows} rows identical in both runs ({ncols} columns each)")
    print(f"{passed} of {a.repeat} pairs identical")
    return 0 if passed == a.repeat else 1


if __name__ == "__main__":
    sys.exit(main())
