#!/usr/bin/env python3
"""Closed-loop test of the robot bridge against the direct run (issue 18): the same mission
(default the demo mission) in real time three times, through clients/demo/demo.py:
direct (sim <-> service), via a1-udp and via unitree-dds (sim as the fake robot <-> bridge
<-> service). Each run takes its own DDS domain (demo.py claims one), one after the other,
so the runs see the same machine and a parallel test run never shares their domain.

  bridge_vs_direct_test.py --build BUILD [--mission missions/demo.yaml] [--ratio 1.25]
      [--rt-priority 10] [--bridge-arg=--staleness-timeout=0.1]

Required of each run: it stood up, did not fall, completed the mission, and the
service's command lease did not lapse before the mission's end (a lapse stops the robot
for the rest of the mission, so the run says nothing about the bridge). Required of
each bridge run: no packet dropped, and each tracking error of the summary within
RATIO x the direct run's error + an absolute floor (FLOORS: what a near-zero direct error
may grow by without failing: 0.02 m/s on vx and vy, 0.03 rad/s on the yaw rate, 0.003 m
on the height, about the spread of repeated direct runs on a busy machine).
With --rt-priority P (default 10) the sim, the service and the bridge run SCHED_FIFO P and
the demo (with the mission runner) SCHED_FIFO P - 5 where permitted: beside two real-time
processes per core the runner, at the default priority, was starved for more than its 2 s
lease on a loaded machine (load average 17-46 here), in direct runs as well.
Printed: every error and its bound, the latency at the robot (the fake robot's clock from
its state to the command answering it) p50/p99, the bridge's own p50/p99 (state received ->
command sent) and the state rate at the robot.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# summary key -> (label, absolute floor added to the bound)
FLOORS = {
    "vx_rms_error": ("vx RMS", 0.02),
    "vy_rms_error": ("vy RMS", 0.02),
    "yaw_rate_rms_error": ("yaw rate RMS", 0.03),
    "height_rms_error": ("height RMS", 0.003),
}
LAPSE = re.compile(r"\[service\] lease .* lapsed at t=(\S+)")
SIM_SECONDS = re.compile(r"quadmpc-sim summary: .*?sim ([0-9.]+) s in ([0-9.]+) s wall .*?states (\d+)")


def realtime_prefix(priority):
    """chrt -f PRIORITY where SCHED_FIFO is permitted, else nothing (said once)."""
    if priority <= 0:
        return []
    probe = subprocess.run(["chrt", "-f", str(priority), "true"], capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"info SCHED_FIFO not permitted for the demo ({probe.stderr.strip()}): default scheduler")
        return []
    return ["chrt", "-f", str(priority)]


def run_demo(a, via):
    """One demo run; returns (summary dict or None, output dir)."""
    out = os.path.join(a.build, "closed_loop", "bridge_vs_direct", via or "direct")
    cmd = realtime_prefix(max(1, a.rt_priority - 5)) + [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", a.build,
           "--mission", os.path.join(ROOT, a.mission), "--no-plots", "--out", out, "--realtime"]
    if a.rt_priority:
        cmd += ["--rt-priority", str(a.rt_priority)]
    if via:
        cmd += ["--via", via] + [f"--bridge-arg={x}" for x in a.bridge_arg]
    print("$ " + " ".join(cmd), flush=True)
    run = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=600)
    path = os.path.join(out, "summary.json")
    if not os.path.exists(path):
        print(run.stdout[-3000:])
        return None, out
    return json.load(open(path)), out


def check_run(name, s, out, check):
    """The run itself: stood up, no fall, completed; the service's lease lapses shown."""
    check(s is not None, f"{name}: summary written")
    if s is None:
        return False
    sim = s.get("sim") or {}
    check(s.get("stood_up") is True and s.get("fell") is False and s.get("outcome") == "completed",
          f"{name}: stood up {s.get('stood_up')}, fell {s.get('fell')} {s.get('fall_reason') or ''}, "
          f"outcome {s.get('outcome')}; unanswered states {sim.get('unanswered_percent')} %, "
          f"sim slips {sim.get('slips')} ({sim.get('slipped_s')} s)")
    service_log = os.path.join(out, "logs", "service.log")
    lapses = []
    if os.path.exists(service_log):
        lapses = [float(t) for t in LAPSE.findall(open(service_log, errors="replace").read())]
    during = [t for t in lapses if t < s.get("mission_duration_s", 0.0)]
    check(not during, f"{name}: no command lease lapse during the mission (lapses at t={lapses}; "
                      f"after its end, {s.get('mission_duration_s')} s, the runner has stopped)")
    return not during


def compare(name, direct, s, ratio, check):
    for key, (label, floor) in FLOORS.items():
        d, v = direct.get(key), s.get(key)
        if d is None or v is None:
            check(False, f"{name}: {label} missing (direct {d}, {name} {v})")
            continue
        bound = ratio * d + floor
        check(v <= bound, f"{name}: {label} {v:.4f} <= {ratio:g} x direct {d:.4f} + {floor:g} = {bound:.4f}")


def state_rate(out):
    """States per second of sim time the fake robot published, from its summary line."""
    try:
        found = SIM_SECONDS.findall(open(os.path.join(out, "logs", "sim.log"), errors="replace").read())
    except OSError:
        return None
    return int(found[-1][2]) / float(found[-1][0]) if found and float(found[-1][0]) > 0 else None


def report_latency(name, s, out, check):
    b = s.get("bridge") or {}
    sim = s.get("sim") or {}
    robot = sim.get("answer_latency_ms") or {}
    bridge = b.get("latency_ms") or {}
    check(b.get("states", 0) > 0 and b.get("packets_dropped") == 0,
          f"{name}: bridge {b.get('states')} states, {b.get('packets_dropped')} packets dropped, "
          f"{b.get('sent')} commands sent ({b.get('damping_sent')} damping, {b.get('stale_trips')} stale trips)")
    rate = state_rate(out)
    print(f"figure {name}: latency at the robot p50 {robot.get('p50')} p99 {robot.get('p99')} "
          f"max {robot.get('max')} ms; in the bridge p50 {bridge.get('p50')} p99 {bridge.get('p99')} ms; "
          f"{rate if rate is None else round(rate)} states per s of sim time at the robot", flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--mission", default="missions/demo.yaml")
    p.add_argument("--ratio", type=float, default=1.25)
    p.add_argument("--rt-priority", type=int, default=10)
    p.add_argument("--bridge-arg", action="append", default=[], help="a flag for the bridge (--bridge-arg=--x=1)")
    a = p.parse_args()
    a.build = os.path.abspath(a.build)
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text, flush=True)
        if not ok:
            failures.append(text)

    direct, out = run_demo(a, None)
    direct_ok = check_run("direct", direct, out, check)
    runs = {"direct": direct}
    for via in ("a1-udp", "unitree-dds"):
        s, out = run_demo(a, via)
        runs[via] = s
        comparable = check_run(via, s, out, check)
        if s is None:
            continue
        report_latency(via, s, out, check)
        if comparable and direct_ok:
            compare(via, direct, s, a.ratio, check)
    for name, s in runs.items():
        values = ", ".join(f"{label} {(s or {}).get(key)}" for key, (label, _) in FLOORS.items())
        print(f"figures {name}: {values}")
    print(f"{len(failures)} check(s) failed" if failures else "PASS")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
