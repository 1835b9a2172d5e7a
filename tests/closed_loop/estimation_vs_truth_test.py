#!/usr/bin/env python3
"""Closed-loop test of the state estimate by what it does to the walking (issue 16): one
mission run twice lock-step through clients/demo/demo.py, with the controller stepping on
the sim's ground truth and on the estimate from the sensors (the default sensor model),
and the sensors run's tracking errors held to RATIO x the ground-truth run's + a floor.

  estimation_vs_truth_test.py --build BUILD [--mission missions/test_trot_forward.yaml]
      [--compare vx --compare height] [--ratio 1.25] [--config CONFIG.yaml]
      [--sim-config SIM.yaml]

Required of each run: it stood up, did not fall, completed, missed no command. Required
of the sensors run: each --compare quantity's RMS tracking error (summary: the trunk's
true motion against the command) <= RATIO x the ground-truth run's + FLOORS[quantity]
(the floors of bench/estimation/tracking.py, which measures every closed_loop mission so).
--config / --sim-config: the service's / the sim's YAML for both runs (e.g. a sim
sensor_delay the estimator does not expect, to see the test fail). A run whose command
lease (wall clock) lapsed mid-mission, its runner starved on a loaded machine, is run
again (twice at most): slowed to a stand, it says nothing about the estimate.
Prints every figure and its bound.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# quantity -> (summary key, label, absolute floor added to the bound)
FLOORS = {
    "vx": ("vx_rms_error", "vx RMS", 0.005),
    "vy": ("vy_rms_error", "vy RMS", 0.005),
    "yaw_rate": ("yaw_rate_rms_error", "yaw rate RMS", 0.01),
    "height": ("height_rms_error", "height RMS", 0.0005),
}
LAPSE = re.compile(r"\[service\] lease .* lapsed at t=(\S+)")
ATTEMPTS = 3


def run_demo(a, source):
    """One lock-step run; returns its summary or None."""
    out = os.path.join(a.build, "closed_loop", "estimation_vs_truth", source)
    cmd = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", a.build,
           "--mission", os.path.join(ROOT, a.mission), "--estimation", source, "--no-plots", "--out", out]
    if a.config:
        cmd += ["--config", os.path.abspath(a.config)]
    if a.sim_config:
        cmd += ["--sim-config", os.path.abspath(a.sim_config)]
    summary_file = os.path.join(out, "summary.json")
    for attempt in range(1, ATTEMPTS + 1):
        print("$ " + " ".join(cmd), flush=True)
        if os.path.exists(summary_file):
            os.remove(summary_file)
        run = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             timeout=600)
        if not os.path.exists(summary_file):
            print(run.stdout[-3000:])
            return None
        s = json.load(open(summary_file))
        log = os.path.join(out, "logs", "service.log")
        lapses = [float(t) for t in LAPSE.findall(open(log, errors="replace").read())] if os.path.exists(log) else []
        if not [t for t in lapses if t < s.get("mission_duration_s", 0.0)]:
            return s
        print(f"info {source}: the command lease lapsed at t={lapses} (a starved mission runner), "
              f"attempt {attempt} of {ATTEMPTS}", flush=True)
    return s


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--mission", default="missions/test_trot_forward.yaml")
    p.add_argument("--compare", action="append", choices=list(FLOORS), help="default: vx and height")
    p.add_argument("--ratio", type=float, default=1.25)
    p.add_argument("--config")
    p.add_argument("--sim-config")
    a = p.parse_args()
    a.build = os.path.abspath(a.build)
    compare = a.compare or ["vx", "height"]
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text, flush=True)
        if not ok:
            failures.append(text)

    runs = {}
    for source in ("ground_truth", "sensors"):
        s = run_demo(a, source)
        runs[source] = s
        check(s is not None, f"{source}: summary written")
        if s is None:
            continue
        check(s.get("stood_up") is True and s.get("fell") is False and s.get("outcome") == "completed"
              and s.get("missed_commands") == 0,
              f"{source}: stood up {s.get('stood_up')}, fell {s.get('fell')} {s.get('fall_reason') or ''}, "
              f"outcome {s.get('outcome')}, missed commands {s.get('missed_commands')}")
        e = s.get("estimation") or {}
        check(e.get("source") == source, f"{source}: the service stepped on {e.get('source')}")
    truth, sensors = runs["ground_truth"], runs["sensors"]
    if truth is not None and sensors is not None:
        for q in compare:
            key, label, floor = FLOORS[q]
            t, v = truth.get(key), sensors.get(key)
            if t is None or v is None:
                check(False, f"{label} missing (ground truth {t}, sensors {v})")
                continue
            bound = a.ratio * t + floor
            check(v <= bound, f"{label} {v:.4f} <= {a.ratio:g} x ground truth {t:.4f} + {floor:g} = {bound:.4f} "
                              f"(ratio {v / t if t > 0 else float('inf'):.3f})")
        for q in FLOORS:
            if q not in compare:
                key, label, _ = FLOORS[q]
                print(f"     {label} ground truth {truth.get(key)}, sensors {sensors.get(key)} (not checked)")
        print(f"     estimation (sensors): {json.dumps({k: sensors['estimation'].get(k) for k in ('velocity_rms_error', 'height_rms_error', 'contact_delay_ms', 'false_contacts')})}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
