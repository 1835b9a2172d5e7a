"""What the closed-loop fault tests share: running the demo on the fault mission, reading
its summary, the checks every fault run must pass (the service answered each real state,
the sim missed no command) and the report at the end."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MISSION = os.path.join(ROOT, "missions", "test_fault_trot.yaml")


def run_demo(build, out, *args):
    """The demo on the fault mission (lock-step, no plots) with `args`; its completed process."""
    return subprocess.run(
        [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", build,
         "--mission", MISSION, "--no-plots", "--out", out, *args],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)


def read_summary(out, demo):
    """The run's summary.json, or None (said, with the demo's output) when it has none."""
    path = os.path.join(out, "summary.json")
    if not os.path.exists(path):
        print(demo.stdout[-3000:])
        print(f"FAIL: no summary (demo exit {demo.returncode})")
        return None
    with open(path) as f:
        return json.load(f)


def answer_failures(summary, unanswered_allowed=0):
    """Every real state answered (at most `unanswered_allowed` rows without an answer: an
    injected sample may take a real one's row) and no command missed by the sim."""
    failures = []
    unanswered = summary.get("run", {}).get("states_unanswered_in_log", 1)
    if unanswered > unanswered_allowed:
        failures.append(f"{unanswered} rows without the controller's answer")
    if summary.get("missed_commands", 1) != 0:
        failures.append(f"the sim missed {summary.get('missed_commands')} commands")
    return failures


def report(failures, demo):
    """Prints each failure (and the demo's output tail when there is one); the exit status."""
    for f in failures:
        print(f"FAIL: {f}")
    if failures:
        print(demo.stdout[-2000:])
        return 1
    print("PASS")
    return 0
