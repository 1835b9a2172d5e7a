#!/usr/bin/env python3
"""Closed-loop test: the real quadmpc-sim, quadmpc-service and quadmpc-mission over DDS
loopback (lock-step), started by the demo orchestrator, then the mission summary checked.

  run_mission_test.py --build BUILD --mission missions/test_trot_forward.yaml \
      [--formulation F --solver S] [--estimation sensors|ground_truth] [--track vx 0.5 0.10] [--max-tilt-deg 3] [--height 0.28 0.02]
      [--max-touchdown-force 136] [--max-touchdown-median 122] [--tag NAME] [--drop-percent P]
      [--profile secure]
      [--realtime [--rt-priority N] --max-unanswered-percent P [--hogs N --rt-max-unanswered-percent Q]]

Always required: the robot stood up and did not fall, and the sim missed no command
(lock-step) or left at most P % of its states unanswered (--realtime: the sim on the wall
clock; the demo's default real-time scheduling, or --rt-priority N, 0 = off).
--hogs N: where real-time scheduling is permitted (root, CAP_SYS_NICE or ulimit -r), N CPU
hogs run beside the mission, the service's log must show SCHED_FIFO in force, and at most Q
% (--rt-max-unanswered-percent) of the states may go unanswered; where it is not
permitted, no hogs (the default scheduler does not hold a trot beside them) and P applies,
which the output says.
--track KEY VALUE REL: in the locomotion segment(s) commanded KEY=VALUE (after the 1 s
settling window), the mean measured KEY is within REL*|VALUE| of VALUE.
--max-touchdown-force N: in locomotion, the largest measured normal force of any foot within
20 ms after its contact begins (log.csv, one row per RobotState) is at most N newtons.
--profile secure: every program under DDS Security, each with its own role's identity,
from material deploy/secure-init.sh makes in the run's output directory for this run.
--drop-percent P: every participant drops P % of the DATA messages it sends
(QUADMPC_DDS_DROP_PERCENT, a lossy loopback transport): lost samples must be repaired by
DDS fast enough that the lock-step sim still misses no command.
Always checked as well: the summary's `estimation` object (issue 16) has its keys and
scored states, and its errors are within ESTIMATION_BOUNDS for the source the run used
(--estimation: the service's, passed on by the demo; default the config's).
Prints the figures it checked, so a CI log shows them; on a failure, the end of each
process log.
"""
import argparse
import csv
import json
import os
import contextlib
import subprocess
import sys

from cpu_hogs import cpu_hogs

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
from demo import DEFAULT_RT_PRIORITY, realtime_refusal  # noqa: E402
LEGS = ("FR", "FL", "RR", "RL")
TOUCHDOWN_WINDOW_S = 0.02

# Bounds on |value| in the summary's `estimation` object, by its `source`; None: not
# checked. ground_truth: the controller steps on the very RobotState it is scored against,
# so every error is 0. sensors (the default): the targets for a trot (velocity 0.05 m/s
# RMS, xy drift 1 % of the distance walked, height 1 cm RMS), the AHRS's yaw drift (the
# sim's 0.5 deg/min, twice over), touchdowns believed 10 ms after the true ones on average
# (a few false and missed ones at stand-up are not checked). The drift is a fraction of
# the distance walked, so it is checked on runs that walk DRIFT_MIN_DISTANCE_M at least:
# a short walk over a long time (sidestep: 3.1 m in 16 s, 2.8 %) measures drift per
# second, which the figure does not claim to bound.
ESTIMATION_BOUNDS = {
    "ground_truth": {"velocity_rms_error": 1e-9, "xy_drift_per_m": 1e-9, "height_rms_error": 1e-9,
                     "yaw_drift_deg": 1e-9, "contact_delay_ms": 1e-9, "contact_delay_max_ms": 1e-9,
                     "false_contacts": 0, "missed_contacts": 0},
    "sensors": {"velocity_rms_error": 0.05, "xy_drift_per_m": 0.01, "height_rms_error": 0.01,
                "yaw_drift_deg": 2.0, "contact_delay_ms": 10.0, "contact_delay_max_ms": None,
                "false_contacts": None, "missed_contacts": None},
}
DRIFT_MIN_DISTANCE_M = 5.0
MIN_TOUCHDOWNS = 10
ESTIMATION_KEYS = ("source", "samples", "velocity_rms_error", "xy_drift_per_m", "distance_walked_m",
                   "height_rms_error", "yaw_drift_deg", "contact_delay_ms", "contact_delay_max_ms",
                   "matched_touchdowns", "false_contacts", "missed_contacts")


def check_estimation(e, check, overrides=()):
    """The `estimation` object: keys, scored states, errors within ESTIMATION_BOUNDS (with
    (key, bound) `overrides` for this run)."""
    missing = [k for k in ESTIMATION_KEYS if k not in (e or {})]
    check(not missing, f"estimation keys present{': missing ' + ', '.join(missing) if missing else ''}")
    if missing:
        return
    bounds = dict(ESTIMATION_BOUNDS.get(e["source"]) or {}) or None
    for key, bound in overrides:
        if bounds is not None and key in bounds:
            bounds[key] = float(bound)
    check(bounds is not None and e["samples"] > 0,
          f"estimation source {e['source']}, {e['samples']} states scored")
    for key, bound in (bounds or {}).items():
        value = e[key]
        short = key == "xy_drift_per_m" and e["distance_walked_m"] < DRIFT_MIN_DISTANCE_M
        few = key == "contact_delay_ms" and e["matched_touchdowns"] < MIN_TOUCHDOWNS
        if bound is None or value is None or ((short or few) and e["source"] == "sensors"):
            # not checked, not measured (no touchdown), or a walk too short for a fraction,
            # or too few touchdowns for a mean (stand_hold's one, at stand-up)
            print(f"     estimation {key} {value} (not checked)")
            continue
        check(abs(value) <= bound, f"estimation {key} {value:.4g} <= {bound:g}")


def touchdown_peaks(log_file):
    """Per foot: the peak measured normal force within TOUCHDOWN_WINDOW_S after each contact
    onset (0 -> 1) while locomotion is commanded and running."""
    rows = list(csv.DictReader(open(log_file)))
    peaks = {leg: [] for leg in LEGS}
    for leg in LEGS:
        contact, force = "contact_" + leg, "normal_force_" + leg
        for i in range(1, len(rows)):
            r = rows[i]
            if r["cmd_mode"] != "locomotion" or r["ctrl_state"] != "locomotion":
                continue
            if not (r[contact] == "1" and rows[i - 1][contact] == "0"):
                continue
            t0, peak, j = float(r["t"]), 0.0, i
            while j < len(rows) and float(rows[j]["t"]) - t0 <= TOUCHDOWN_WINDOW_S + 1e-9:
                peak = max(peak, float(rows[j][force]))
                j += 1
            peaks[leg].append(peak)
    return peaks


def make_secure_material(out):
    """A fresh CA, identities and signed grants for this run (deploy/secure-init.sh)."""
    secure = os.path.join(out, "secure")
    init = subprocess.run([os.path.join(ROOT, "deploy", "secure-init.sh"), "--force", secure],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if init.returncode != 0:
        sys.exit(f"FAIL: secure init: {init.stdout.strip()}")
    return secure


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--mission", required=True)
    p.add_argument("--formulation")
    p.add_argument("--solver")
    p.add_argument("--estimation", choices=["sensors", "ground_truth"])
    p.add_argument("--track", nargs=3, action="append", default=[], metavar=("KEY", "VALUE", "REL"))
    p.add_argument("--max-tilt-deg", type=float)
    p.add_argument("--height", nargs=2, type=float, metavar=("TARGET", "TOL"))
    p.add_argument("--max-touchdown-force", type=float, metavar="N",
                   help="bound on each foot's highest touchdown peak")
    p.add_argument("--max-touchdown-median", type=float, metavar="N",
                   help="bound on each foot's median touchdown peak (robust to one hard landing)")
    p.add_argument("--tag", help="output directory name under BUILD/closed_loop (default from the mission)")
    p.add_argument("--drop-percent", type=int, default=0)
    p.add_argument("--profile", choices=["loopback", "secure"], default="loopback")
    p.add_argument("--realtime", action="store_true")
    p.add_argument("--via", choices=["a1-udp", "unitree-dds"], help="through quadmpc-bridge (implies --realtime)")
    p.add_argument("--bridge-arg", action="append", default=[], help="a flag for the bridge (--bridge-arg=--x=1)")
    p.add_argument("--rt-priority", type=int, help="passed to the demo (default: the demo's)")
    p.add_argument("--max-unanswered-percent", type=float, default=0.0)
    p.add_argument("--hogs", type=int, default=0,
                   help="CPU hogs beside a real-time run, where real-time scheduling is permitted")
    p.add_argument("--rt-max-unanswered-percent", type=float,
                   help="the bound with --hogs and real-time scheduling in force")
    p.add_argument("--sim-config", help="the sim's YAML (e.g. a platform), passed to the demo")
    p.add_argument("--estimation-bound", nargs=2, action="append", default=[], metavar=("KEY", "BOUND"),
                   help="this run's bound on estimation.KEY instead of ESTIMATION_BOUNDS'")
    p.add_argument("--min-contacts", nargs=2, action="append", default=[], metavar=("KIND", "N"),
                   help="at least N early or late touchdowns handled (fault_counters.KIND_contacts)")
    a = p.parse_args()

    name = os.path.splitext(os.path.basename(a.mission))[0]
    tag = a.tag or "-".join(x for x in (name, a.formulation, a.solver) if x)
    out = os.path.join(a.build, "closed_loop", tag)
    cmd = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", a.build,
           "--mission", os.path.join(ROOT, a.mission), "--no-plots", "--out", out]
    if a.formulation:
        cmd += ["--formulation", a.formulation]
    if a.solver:
        cmd += ["--solver", a.solver]
    if a.estimation:
        cmd += ["--estimation", a.estimation]
    if a.sim_config:
        cmd += ["--sim-config", os.path.join(ROOT, a.sim_config)]
    if a.via:
        a.realtime = True
        cmd += ["--via", a.via] + [f"--bridge-arg={x}" for x in a.bridge_arg]
    if a.realtime:
        cmd.append("--realtime")
    if a.rt_priority is not None:
        cmd += ["--rt-priority", str(a.rt_priority)]
    env = dict(os.environ)
    if a.profile == "secure":
        cmd += ["--profile", "secure"]
        env["QUADMPC_SECURE_DIR"] = make_secure_material(out)
    hogs = 0
    if a.hogs:
        refusal = realtime_refusal(a.rt_priority or DEFAULT_RT_PRIORITY)
        if refusal or a.rt_priority == 0:
            print(f"no CPU hogs: real-time scheduling {'is off' if a.rt_priority == 0 else 'not permitted (' + refusal + ')'}; "
                  f"the bound is {a.max_unanswered_percent} % on an unloaded machine")
        else:
            hogs = a.hogs
            a.max_unanswered_percent = a.rt_max_unanswered_percent
            print(f"{hogs} CPU hogs beside the run, SCHED_FIFO expected, bound {a.max_unanswered_percent} %")
    if a.drop_percent:
        env["QUADMPC_DDS_DROP_PERCENT"] = str(a.drop_percent)
    print("$ " + (f"QUADMPC_DDS_DROP_PERCENT={a.drop_percent} " if a.drop_percent else "") + " ".join(cmd),
          flush=True)
    with cpu_hogs(hogs) if hogs else contextlib.nullcontext():
        run = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             timeout=600, env=env)
    print(run.stdout[-4000:])

    def print_logs():
        for log in ("sim.log", "service.log", "mission.log", "bridge.log"):
            path = os.path.join(out, "logs", log)
            if os.path.exists(path):
                print(f"--- {log} (tail)\n" + "".join(open(path, errors="replace").readlines()[-15:]))

    summary_file = os.path.join(out, "summary.json")
    if not os.path.exists(summary_file):
        print(f"FAIL: no summary written ({summary_file}); demo exit status {run.returncode}")
        print_logs()
        return 1
    s = json.load(open(summary_file))
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text)
        if not ok:
            failures.append(text)

    check(s.get("stood_up") is True, f"stood up: {s.get('stood_up')}")
    check(s.get("fell") is False, f"fell: {s.get('fell')} {s.get('fall_reason') or ''}".strip())
    if a.realtime:
        sim = s.get("sim") or {}
        share = sim.get("unanswered_percent")
        check(share is not None and share <= a.max_unanswered_percent,
              f"unanswered states {sim.get('unanswered_states')} of {sim.get('states_published')} "
              f"({share if share is None else round(share, 2)} %) <= {a.max_unanswered_percent} %; "
              f"sim answer latency ms {sim.get('answer_latency_ms')}, overruns {sim.get('overruns')}, "
              f"slips {sim.get('slips')}")
    else:
        check(s.get("missed_commands", 1) == 0, f"missed commands: {s.get('missed_commands')}")
    check(s.get("outcome") == "completed", f"outcome: {s.get('outcome')}")
    if hogs:
        service_log = open(os.path.join(out, "logs", "service.log"), errors="replace").read()
        start = [line for line in service_log.splitlines() if line.startswith("[service] domain")]
        check(bool(start) and "SCHED_FIFO" in start[0],
              f"the service ran under SCHED_FIFO beside the hogs: {start[0].rsplit(';', 1)[-1].strip() if start else 'no start line'}")
        timing = [line for line in service_log.splitlines() if "answer timing" in line]
        if timing:
            print(timing[-1])
    if a.via:
        b = s.get("bridge") or {}
        check(b.get("states", 0) > 0 and b.get("packets_dropped") == 0,
              f"bridge: {b.get('states')} states, {b.get('packets_dropped')} packets dropped, "
              f"{b.get('commands')} commands, {b.get('sent')} sent ({b.get('damping_sent')} damping, "
              f"{b.get('stale_trips')} stale trips)")
        robot = (s.get("sim") or {}).get("answer_latency_ms") or {}
        # (unitree-dds: state written on rt/lowstate -> its LowCmd_ taken from rt/lowcmd)
        bridge = b.get("latency_ms") or {}
        print(f"latency at the robot (LowState sent -> its LowCmd received): p50 {robot.get('p50')} "
              f"p99 {robot.get('p99')} max {robot.get('max')} ms; in the bridge (state received -> "
              f"command sent): p50 {bridge.get('p50')} p99 {bridge.get('p99')} ms")
    if a.max_tilt_deg is not None:
        tilt = max(s.get("max_roll_deg", 99), s.get("max_pitch_deg", 99))
        check(tilt <= a.max_tilt_deg, f"max tilt {tilt:.2f} deg <= {a.max_tilt_deg}")
    if a.max_touchdown_force is not None or a.max_touchdown_median is not None:
        peaks = touchdown_peaks(os.path.join(out, "log.csv"))
        count = sum(len(v) for v in peaks.values())
        check(count > 0, f"touchdowns in locomotion: {count}")
        for leg in LEGS:
            if not peaks[leg]:
                continue
            ordered = sorted(peaks[leg])
            top, median = ordered[-1], ordered[len(ordered) // 2]
            if a.max_touchdown_force is not None:
                check(top <= a.max_touchdown_force,
                      f"{leg} touchdown peak force {top:.1f} N <= {a.max_touchdown_force:.0f} "
                      f"(median {median:.1f} N, {len(ordered)} touchdowns)")
            if a.max_touchdown_median is not None:
                check(median <= a.max_touchdown_median,
                      f"{leg} median touchdown peak {median:.1f} N <= {a.max_touchdown_median:.0f} "
                      f"({len(ordered)} touchdowns)")
    if a.via:
        # The bridge numbers its own states (a robot has no RobotState seq to follow), so the
        # runner cannot pair the service's estimates with the sim's truth: not scored here.
        print("estimation not scored through a bridge (its SensorState seq is its own)")
    else:
        check_estimation(s.get("estimation"), check, a.estimation_bound)
    for kind, n in a.min_contacts:
        got = (s.get("fault_counters") or {}).get(f"{kind}_contacts", 0)
        check(got >= int(n), f"{kind} touchdowns handled: {got} >= {n}")
    segments = [g for g in s.get("segments", []) if g.get("settled_samples", 0) > 0]
    if a.height:
        target, tol = a.height
        last = segments[-1] if segments else {}
        h = last.get("mean_height")
        check(h is not None and abs(h - target) <= tol, f"mean height {h} within {tol} of {target}")
    for key, value, rel in a.track:
        value, rel = float(value), float(rel)
        chosen = [g for g in segments if g.get("mode") == "locomotion" and abs(g.get("cmd_" + key, 0) - value) < 1e-9]
        if not chosen:
            check(False, f"no settled locomotion segment with cmd_{key} = {value}")
            continue
        for g in chosen:
            m = g.get("mean_" + key)
            check(m is not None and abs(m - value) <= rel * abs(value),
                  f"mean {key} {m:+.3f} vs commanded {value:+.3f} (tolerance {rel:.0%}), t {g['t_start']:.1f}-{g['t_end']:.1f} s")
    print(f"figures: vx_rms {s.get('vx_rms_error')}, vy_rms {s.get('vy_rms_error')}, "
          f"yaw_rms {s.get('yaw_rate_rms_error')}, height_rms {s.get('height_rms_error')}, "
          f"mpc_solve_ms {s.get('mpc_solve_ms')}, latency_ms {s.get('control_latency_ms')}")
    if run.returncode != 0 and not failures:
        check(False, f"demo exit status {run.returncode}")
    if failures:
        print_logs()
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
