#!/usr/bin/python3
"""quadmpc demo: the simulator, the MPC service and a mission, over DDS on loopback.

Starts quadmpc-sim (lock-step, the mission's start pose and pushes), quadmpc-service and
quadmpc-mission as separate processes on the loopback profile and a fresh random domain,
shows one live progress line, cleans every process up on exit or Ctrl-C, then prints a
summary table and writes summary.json, log.csv, logs/ and PNG plots into out/demo/.

Python 3 with Debian's python3-yaml and python3-matplotlib only.
"""
import argparse
import ctypes
import json
import os
import re
import resource
import select
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import dds_domain  # noqa: E402

# The programs the demo runs: their folder in the build tree (build/<subdir>/<name>, as
# ./quadmpc knows them) and what they are.
PROGRAMS = {
    "quadmpc-sim": ("sim/node", "the Simbody A1 simulator"),
    "quadmpc-service": ("service/node", "the MPC controller service"),
    "quadmpc-mission": ("clients/mission", "the mission runner"),
    "quadmpc-bridge": ("bridge", "the robot bridge (only with --via)"),
}
# Programs every run needs (the bridge only with --via).
DIRECT_PROGRAMS = ("quadmpc-sim", "quadmpc-service", "quadmpc-mission")
BRIDGE_SUMMARY = re.compile(r"quadmpc-bridge summary: states (\d+), packets dropped (\d+), commands (\d+), "
                            r"sent (\d+) \(damping (\d+)\), stale trips (\d+), latency state received -> command sent "
                            r"p50 (\S+) p99 (\S+) ms")


# --realtime without --rt-priority: SCHED_FIFO 80 and locked memory for the sim, the
# service (its MPC worker at 79) and the bridge, and RECORDER_PRIORITY_BELOW lower for the
# mission runner (so a loaded machine does not starve the recorder, whose catching up then
# costs the loop's programs repair traffic, and it never preempts the loop).
DEFAULT_RT_PRIORITY = 80
RECORDER_PRIORITY_BELOW = 30
CAP_SYS_NICE = 23


def realtime_refusal(priority):
    """Why this process may not use SCHED_FIFO `priority` (None: it may): root, the
    CAP_SYS_NICE capability or an RLIMIT_RTPRIO of at least `priority` allow it."""
    if os.geteuid() == 0:
        return None
    try:
        with open("/proc/self/status") as f:
            caps = next((int(line.split()[1], 16) for line in f if line.startswith("CapEff:")), 0)
        if caps & (1 << CAP_SYS_NICE):
            return None
    except OSError:
        pass

    soft, _ = resource.getrlimit(resource.RLIMIT_RTPRIO)
    if soft == resource.RLIM_INFINITY or soft >= priority:
        return None
    return (f"not root, no CAP_SYS_NICE, and the real-time priority limit is {soft} "
            f"(ulimit -r; rtprio in /etc/security/limits.conf)")


def choose_realtime_scheduling(args):
    """--realtime: the SCHED_FIFO priority and mlockall the programs get (args updated);
    says what it chose, and why not when the OS does not allow it."""
    if args.rt_priority is None:
        refusal = realtime_refusal(DEFAULT_RT_PRIORITY) if args.realtime else "off"
        if args.realtime and refusal:
            say(f"real-time scheduling not permitted ({refusal}): the programs run on the default "
                f"scheduler, and a loaded machine will make the robot miss states and may make it "
                f"fall (README: Real time)")
        args.rt_priority = DEFAULT_RT_PRIORITY if not refusal else 0
        args.mlockall = args.mlockall or not refusal
    if not 0 <= args.rt_priority <= 99:
        raise ValueError(f"--rt-priority must be in [0, 99], got {args.rt_priority}")
    if args.rt_priority:
        say(f"real-time scheduling: SCHED_FIFO {args.rt_priority} for the sim and the service"
            f"{' and the bridge' if args.via else ''}, the mission runner at "
            f"{recorder_priority(args.rt_priority)}{', memory locked' if args.mlockall else ''}")


def recorder_priority(priority):
    return max(1, priority - RECORDER_PRIORITY_BELOW)


def bridge_ports(domain):
    """UDP ports of a run through a1-udp: (fake robot, bridge), distinct per DDS domain."""
    return 20000 + 4 * domain, 20001 + 4 * domain


def bridge_counters(log_path):
    """The bridge's own summary line, or None."""
    try:
        with open(log_path, errors="replace") as f:
            matches = BRIDGE_SUMMARY.findall(f.read())
    except OSError:
        return None
    if not matches:
        return None
    states, dropped, commands, sent, damping, stale, p50, p99 = matches[-1]
    return {"states": int(states), "packets_dropped": int(dropped), "commands": int(commands),
            "sent": int(sent), "damping_sent": int(damping), "stale_trips": int(stale),
            "latency_ms": {"p50": _number(p50), "p99": _number(p99)}}


def say(text):
    print(f"[demo] {text}", file=sys.stderr, flush=True)


def program_path(build, name):
    """Where `name` is built: build/<subdir>/<name>. Never searched for, since build/ may
    also hold other trees (the presets' build/debug, build/portable, build/core)."""
    return os.path.join(build, PROGRAMS[name][0], name)


def find_program(build, name):
    """The built executable `name` in `build`, or None."""
    path = program_path(build, name)
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


_libc = None


def _die_with_parent():
    """In the child: SIGTERM when the demo dies, even by SIGKILL (no orphans)."""
    global _libc
    try:
        if _libc is None:
            _libc = ctypes.CDLL("libc.so.6", use_errno=True)
        _libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class Children:
    """The demo's processes: one process group, stopped in reverse start order."""

    def __init__(self):
        self.procs = []  # (name, Popen, log file)
        self.pgid = None
        self.log_paths = {}  # name -> its log file's path

    def start(self, name, argv, log_path, stdout_pipe=False):
        log = open(log_path, "w")
        log.write("$ " + " ".join(argv) + "\n")
        log.flush()

        def preexec():
            _die_with_parent()
            os.setpgid(0, self.pgid or 0)

        proc = subprocess.Popen(
            argv,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE if stdout_pipe else log,
            stderr=log,
            preexec_fn=preexec,
            cwd=ROOT,
        )
        if self.pgid is None:
            self.pgid = proc.pid
        self.procs.append((name, proc, log))
        self.log_paths[name] = log_path
        return proc

    def stop(self, timeout=5.0):
        """SIGTERM each (mission first), wait, then SIGKILL the group's leftovers."""
        for name, proc, _ in reversed(self.procs):
            if proc.poll() is None:
                try:
                    proc.send_signal(signal.SIGTERM)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + timeout
        for name, proc, _ in self.procs:
            try:
                proc.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                say(f"{name} did not stop within {timeout:.0f} s: killing it")
                proc.kill()
                proc.wait()
        if self.pgid is not None:
            try:
                os.killpg(self.pgid, signal.SIGKILL)  # anything they started
            except (ProcessLookupError, PermissionError):
                pass
        for _, _, log in self.procs:
            log.close()

    def exited(self):
        """(name, code) of the first child that has exited, else None."""
        for name, proc, _ in self.procs:
            code = proc.poll()
            if code is not None:
                return name, code
        return None


def tail(path, lines=15):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])
    except OSError:
        return ""


SIM_SUMMARY = re.compile(
    r"quadmpc-sim summary: .*?states (\d+) .*?missed (\d+) .*?watchdog trips (\d+), overruns (\d+), "
    r"slips (\d+) \(([0-9.]+) s\)(?:, answer latency p50 (\S+) p99 (\S+) max (\S+) ms)?")


def _number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return None if value != value else value  # NaN (nothing answered) -> None


def sim_counters(log_path):
    """The sim's own summary line (states published, unanswered, overruns, slips), or None."""
    try:
        with open(log_path, errors="replace") as f:
            matches = SIM_SUMMARY.findall(f.read())
    except OSError:
        return None
    if not matches:
        return None
    states, missed, trips, overruns, slips, slipped, p50, p99, worst = matches[-1]
    states, missed = int(states), int(missed)
    return {"states_published": states, "unanswered_states": missed,
            "unanswered_percent": 100.0 * missed / states if states else None,
            "watchdog_trips": int(trips), "overruns": int(overruns), "slips": int(slips),
            "slipped_s": float(slipped),
            "answer_latency_ms": {"p50": _number(p50), "p99": _number(p99), "max": _number(worst)}}


def load_mission(path):
    import yaml

    with open(path) as f:
        return yaml.safe_load(f) or {}


def shown_gait(mode, gait):
    """The gait as the tables show it: only locomotion walks a gait (a stand or sit command
    still carries the last gait sent, which the controller does not use)."""
    return gait if mode == "locomotion" else "-"


def progress_line(p):
    cmd = f"cmd vx {p.get('cmd_vx', 0):+.2f} vy {p.get('cmd_vy', 0):+.2f} yaw {p.get('cmd_yaw_rate', 0):+.2f}"
    return (f"t {p.get('t', 0):6.2f} / {p.get('duration', 0):.1f} s | mode {p.get('mode', '?'):<10} "
            f"gait {shown_gait(p.get('mode'), p.get('gait', '?')):<6} | {cmd} | speed {p.get('speed', 0):4.2f} m/s "
            f"height {p.get('height', 0):.3f} m | {p.get('state', '?')}"
            + (" | FELL" if p.get("fell") else ""))


def fmt(value, spec="{:.3f}", unit=""):
    if value is None:
        return "-"
    return spec.format(value) + (f" {unit}" if unit else "")


def states_recorded(run):
    """'N of M published (L lost ...)': what the log holds of the sim's states."""
    if "states_published" not in run:
        return "-"
    text = f"{run.get('states_received', 0)} of {run['states_published']} published"
    lost = run.get("states_lost", 0)
    text += f" ({lost} lost in {run.get('state_gaps', 0)} gaps, longest {run.get('longest_state_gap', 0)})" \
        if lost else " (none lost)"
    unanswered = run.get("states_unanswered_in_log", 0)
    if unanswered:
        text += f"; {unanswered} rows without the controller's answer"
    return text


def estimation_line(e):
    """The six figures of the `estimation` summary (issue 16) in one line."""
    if not e or not e.get("samples"):
        return "-"
    drift = e.get("xy_drift_per_m")
    return (f"velocity RMS {fmt(e.get('velocity_rms_error'), '{:.3f}', 'm/s')}, "
            f"xy drift {fmt(None if drift is None else 100 * drift, '{:.2f}', '%')} "
            f"of {e.get('distance_walked_m', 0):.1f} m, "
            f"height RMS {fmt(e.get('height_rms_error'), '{:.4f}', 'm')}, "
            f"yaw drift {fmt(e.get('yaw_drift_deg'), '{:+.2f}', 'deg')}, "
            f"touchdown delay {fmt(e.get('contact_delay_ms'), '{:.1f}', 'ms')} "
            f"(max {fmt(e.get('contact_delay_max_ms'), '{:.1f}')}), "
            f"false contacts {e.get('false_contacts', '-')}")


def summary_table(s):
    """Rows (label, value) of the summary, for the terminal."""
    solve = s.get("mpc_solve_ms", {})
    lat = s.get("control_latency_ms", {})
    sim = s.get("sim")  # the sim's own summary line, when its log had one
    unanswered = str(s.get("missed_commands", "-"))
    if sim:
        unanswered = (f"{sim['unanswered_states']} of {sim['states_published']} "
                      f"({fmt(sim['unanswered_percent'], '{:.2f}')} %)")
    rows = [
        ("mission", f"{s.get('mission')} ({s.get('outcome')})"),
        ("fell", ("YES: " + s.get("fall_reason", "") + f" at {s.get('fell_at', 0):.2f} s")
         if s.get("fell") else "no"),
        ("sim time", fmt(s.get("duration_s"), "{:.2f}", "s")),
        ("distance walked", fmt(s.get("distance_m"), "{:.2f}", "m")
         + f"  (net {fmt(s.get('displacement_m'), '{:.2f}', 'm')})"),
        ("vx RMS error", fmt(s.get("vx_rms_error"), "{:.3f}", "m/s")),
        ("vy RMS error", fmt(s.get("vy_rms_error"), "{:.3f}", "m/s")),
        ("yaw rate RMS error", fmt(s.get("yaw_rate_rms_error"), "{:.3f}", "rad/s")),
        ("height RMS error", fmt(s.get("height_rms_error"), "{:.4f}", "m")),
        ("max |roll| / |pitch|", f"{s.get('max_roll_deg', 0):.1f} / {s.get('max_pitch_deg', 0):.1f} deg"),
        ("MPC solve p50 / p99 / max", f"{fmt(solve.get('p50'), '{:.2f}')} / {fmt(solve.get('p99'), '{:.2f}')}"
         f" / {fmt(solve.get('max'), '{:.2f}')} ms  ({solve.get('count', 0)} solves)"),
        ("control latency p50 / p99", f"{fmt(lat.get('p50'), '{:.2f}')} / {fmt(lat.get('p99'), '{:.2f}')} ms"),
        ("unanswered states (sim)", unanswered),
        ("states recorded", states_recorded(s.get("run", {}))),
        ("estimation" + (f" ({s['estimation']['source']})" if (s.get("estimation") or {}).get("source") else ""),
         estimation_line(s.get("estimation"))),
        ("faults", ", ".join(f"{f['fault']} at {f['t']:.2f} s" for f in s.get("faults", [])) or "none"),
    ]
    if sim:
        answer = sim.get("answer_latency_ms", {})
        rows.append(("answer latency at the sim", f"{fmt(answer.get('p50'), '{:.2f}')} / "
                                                  f"{fmt(answer.get('p99'), '{:.2f}')} / "
                                                  f"{fmt(answer.get('max'), '{:.2f}')} ms (p50 / p99 / max)"))
        rows.append(("sim overruns / slips", f"{sim['overruns']} / {sim['slips']} "
                                             f"({sim['slipped_s']:.3f} s slipped)"))
    run = s.get("run", {})
    if run:
        rows.append(("real-time factor", f"{run.get('realtime_factor', 0):.2f} (wall {run.get('wall_time_s', 0):.1f} s)"))
    return rows


def print_table(rows, out=sys.stdout):
    width = max(len(k) for k, _ in rows)
    print("", file=out)
    print("  " + "quadmpc demo summary".center(width + 40), file=out)
    print("  " + "-" * (width + 40), file=out)
    for key, value in rows:
        print(f"  {key:<{width}}  {value}", file=out)
    print("  " + "-" * (width + 40), file=out)


def segments_table(s, out=sys.stdout):
    segs = s.get("segments", [])
    if not segs:
        return
    print("\n  per command (settled samples only):", file=out)
    print(f"  {'t [s]':>11}  {'mode':<10} {'gait':<6} {'cmd vx':>6} {'vx':>6} {'cmd vy':>6} {'vy':>6}"
          f" {'cmd yaw':>7} {'yaw':>6} {'height':>6}", file=out)
    for g in segs:
        def m(key):
            v = g.get(key)
            return "-" if v is None else f"{v:+.2f}"
        h = g.get("mean_height")
        print(f"  {g['t_start']:5.1f}-{g['t_end']:<5.1f}  {g['mode']:<10} {shown_gait(g['mode'], g['gait']):<6} "
              f"{g['cmd_vx']:+6.2f} "
              f"{m('mean_vx'):>6} {g['cmd_vy']:+6.2f} {m('mean_vy'):>6} {g['cmd_yaw_rate']:+7.2f} "
              f"{m('mean_yaw_rate'):>6} {('-' if h is None else f'{h:.3f}'):>6}", file=out)


def parse_args():
    parser = argparse.ArgumentParser(
        prog="./quadmpc demo",
        description="Closed-loop demo: quadmpc-sim + quadmpc-service + quadmpc-mission over DDS "
                    "(loopback profile, fresh random domain). Writes summary.json, log.csv, logs/ "
                    "and PNG plots into the output directory.")
    parser.add_argument("--mission", default=os.path.join(ROOT, "missions", "demo.yaml"),
                        help="mission file (default missions/demo.yaml)")
    parser.add_argument("--duration", type=float, help="override the mission's duration, s of sim time")
    parser.add_argument("--formulation", help="MPC formulation for the service: condensed, sparse_all_legs, sparse_stance")
    parser.add_argument("--solver", help="QP solver for the service: dual_active_set, admm, riccati_ipm")
    parser.add_argument("--estimation", choices=["sensors", "ground_truth"],
                        help="what the controller steps on: sensors (SensorState through the state "
                             "estimator) or ground_truth (the sim's RobotState); default: the config's")
    parser.add_argument("--sim-config", help="the sim's YAML (sensor model, plant; e.g. "
                                              "sim/sim.example.yaml); the mission's settings apply on top")
    parser.add_argument("--config", help="controller settings YAML for the service (default deploy/config/a1.yaml)")
    parser.add_argument("--realtime", action="store_true",
                        help="sim on the wall clock and the MPC on a worker thread (default: lock-step)")
    parser.add_argument("--rt-priority", type=int,
                        help="SCHED_FIFO priority 1-99 for the sim, the service (its MPC worker one "
                             "lower) and the bridge, the mission runner 30 lower; 0 = off. Default: "
                             f"{DEFAULT_RT_PRIORITY} with --realtime where the OS permits it (root, "
                             "CAP_SYS_NICE or ulimit -r), else off; lock-step: off")
    parser.add_argument("--mlockall", action="store_true",
                        help="lock the programs' memory (on by default with --realtime's default priority)")
    parser.add_argument("--sim-cpu", type=int, help="pin the sim to this CPU")
    parser.add_argument("--service-cpu", type=int, help="pin the service to this CPU")
    parser.add_argument("--viz", action="store_true", help="open the Simbody visualizer (needs a display)")
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "demo"), help="output directory (default out/demo)")
    parser.add_argument("--json", help="also copy the summary JSON here")
    parser.add_argument("--profile", default="loopback",
                        help="DDS profile of every program: loopback (default) or secure (DDS "
                             "Security; material from ./quadmpc secure init in $QUADMPC_SECURE_DIR "
                             "or ~/.config/quadmpc/secure; each program uses its own role)")
    parser.add_argument("--domain", type=int,
                        help="DDS domain (default: a random one in 1..232 that no other quadmpc run here holds)")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory (./quadmpc passes it)")
    parser.add_argument("--via", choices=["a1-udp", "unitree-dds"],
                        help="run through quadmpc-bridge: the sim plays a real robot, an A1 on loopback "
                             "UDP (legged_sdk 3.3 low level) or a Go2-class robot on rt/lowstate + "
                             "rt/lowcmd, with the bridge and its safety layer between it and the service; "
                             "real time (implies --realtime)")
    # Tests only: extra flags for the bridge (e.g. --staleness-timeout 0.05).
    parser.add_argument("--bridge-arg", action="append", default=[], help=argparse.SUPPRESS)
    parser.add_argument("--fake-robot", help=argparse.SUPPRESS)  # tests only: a stand-in for sim + service
    # Tests only: RobotState readers of the test's own (e.g. tests/faults' injector) that
    # the sim waits for as well before it steps.
    parser.add_argument("--extra-state-readers", type=int, default=0, help=argparse.SUPPRESS)
    args = parser.parse_args()
    # The programs run in the repository root, so every path they get is absolute.
    args.mission = os.path.abspath(args.mission)
    args.build = os.path.abspath(args.build)
    if args.fake_robot:
        args.fake_robot = os.path.abspath(args.fake_robot)
    if args.via:
        args.realtime = True
    try:
        choose_realtime_scheduling(args)
    except ValueError as e:
        parser.error(str(e))
    for flag, path in (("--config", args.config), ("--sim-config", args.sim_config)):
        if path and not os.path.isfile(path):
            parser.error(f"{flag} {path}: no such file")
    return args


def find_needed_programs(args):
    """Every program of PROGRAMS found in the build (None where missing), or None after
    saying which of those this run needs are missing."""
    found = {name: find_program(args.build, name) for name in PROGRAMS}
    needed = ["quadmpc-mission"] if args.fake_robot else list(DIRECT_PROGRAMS)
    if args.via and not args.fake_robot:
        needed.append("quadmpc-bridge")
    missing = [n for n in needed if not found[n]]
    if not missing:
        return found
    say("the demo cannot run: these programs are not built in " + args.build + ":")
    for name in missing:
        say(f"  {name} ({PROGRAMS[name][1]}): expected at {program_path(args.build, name)}")
    for name in needed:
        if found[name]:
            say(f"  ({name} is there: {found[name]})")
    say("nothing was started.")
    return None


def command_lines(args, found, sim_args, domain, out):
    """The argv of the mission runner, the service, the sim and the bridge (None when the
    run has none)."""
    env_dds = ["--domain", str(domain), "--profile", args.profile]
    mission_bin = found["quadmpc-mission"]
    mission_argv = [mission_bin, args.mission, "--out", out, "--progress", "json"] + env_dds
    if args.duration:
        mission_argv += ["--duration", str(args.duration)]
    service_argv = [found.get("quadmpc-service") or "", "--report-period", "0"] + env_dds
    if args.formulation:
        service_argv += ["--formulation", args.formulation]
    if args.solver:
        service_argv += ["--solver", args.solver]
    if args.estimation:
        service_argv += ["--estimation", args.estimation]
    if args.config:
        service_argv += ["--config", os.path.abspath(args.config)]
    if args.realtime:
        service_argv.append("--realtime")
    sim_argv = [found.get("quadmpc-sim") or "", "--mode", "realtime" if args.realtime else "lockstep"]
    if args.sim_config:
        sim_argv += ["--config", os.path.abspath(args.sim_config)]
    sim_argv += sim_args + env_dds
    # Step only once the service and the mission runner both read the state, so discovery
    # time never shifts the mission (the run is the same on a loaded machine).
    # Through a bridge the service reads the bridge's SensorState, not the sim's.
    sim_argv += ["--wait-readers", str((1 if args.via else 2) + args.extra_state_readers)]
    bridge_argv = None
    if args.via == "a1-udp":
        robot_port, bridge_port = bridge_ports(domain)
        sim_argv += ["--robot-interface", "a1-udp", "--a1-address", "127.0.0.1", "--a1-port", str(robot_port)]
        bridge_argv = [found.get("quadmpc-bridge") or "", "--robot-interface", "a1-udp",
                       "--robot-address", "127.0.0.1", "--robot-port", str(robot_port),
                       "--local-address", "127.0.0.1", "--local-port", str(bridge_port)] + env_dds
    elif args.via == "unitree-dds":
        sim_argv += ["--robot-interface", "unitree-dds"]
        bridge_argv = [found.get("quadmpc-bridge") or "", "--robot-interface", "unitree-dds",
                       "--robot-domain", str(domain)] + env_dds
    if bridge_argv:
        bridge_argv += args.bridge_arg
    for argv, cpu, priority in ((sim_argv, args.sim_cpu, args.rt_priority),
                                (service_argv, args.service_cpu, args.rt_priority),
                                (bridge_argv, None, args.rt_priority),
                                (mission_argv, None, recorder_priority(args.rt_priority))):
        if argv is None:
            continue
        if args.rt_priority:
            argv += ["--rt-priority", str(priority)]
        if args.mlockall:
            argv.append("--mlockall")
        if cpu is not None:
            argv += ["--cpu", str(cpu)]
    if args.viz:
        if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
            sim_argv.append("--visualize")
        else:
            say("--viz: no display (DISPLAY is not set); running without the visualizer")

    return mission_argv, service_argv, sim_argv, bridge_argv


def catch_stop_signals():
    """From now on SIGINT, SIGTERM and SIGHUP are appended to the list returned."""
    stop_signal = []

    def on_signal(signum, frame):
        stop_signal.append(signum)

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, on_signal)
    return stop_signal


def follow_mission(runner, children, started, stop_signal):
    """Shows the runner's progress until it ends, a program exits early, a signal comes or
    nothing is heard for 60 s. Returns the runner's exit code (None if it did not end)."""
    tty = sys.stdout.isatty()
    mission_code = None
    last = {}
    buffer = b""
    last_print = 0.0
    while True:
        if stop_signal:
            if tty:
                print("", flush=True)
            say(f"signal {stop_signal[0]}: stopping everything")
            break
        ready, _, _ = select.select([runner.stdout], [], [], 0.2)
        if ready:
            chunk = os.read(runner.stdout.fileno(), 65536)
            buffer += chunk
            while b"\n" in buffer:
                line, buffer = buffer.split(b"\n", 1)
                try:
                    p = json.loads(line)
                except ValueError:
                    continue
                if p.get("event") == "progress":
                    last = p
            now = time.monotonic()
            if last and tty:
                sys.stdout.write("\r\x1b[K" + progress_line(last)[: shutil.get_terminal_size().columns - 1])
                sys.stdout.flush()
            elif last and now - last_print > 5.0:
                print(progress_line(last), flush=True)
                last_print = now
            if not chunk:  # the runner closed its stdout: it is finishing
                mission_code = runner.wait()
                break
        exited = children.exited()
        if exited and exited[0] != "quadmpc-mission":
            name, code = exited
            if tty:
                print("", flush=True)
            say(f"{name} exited early with status {code}; the end of its log:")
            sys.stderr.write(tail(children.log_paths[name]))
            break
        if exited:
            mission_code = runner.wait()
            break
        if not last and time.monotonic() - started > 60:
            say("no progress from the mission runner after 60 s; see the logs")
            break
    if tty and last:
        print("", flush=True)
    return mission_code


def report(args, out, logs):
    """Adds the sim's and the bridge's counters to summary.json, prints the tables and
    makes the plots. Returns the summary, or None when the runner wrote none."""
    summary_path = os.path.join(out, "summary.json")
    if not os.path.exists(summary_path):
        say("no summary was written; the end of the mission runner's log:")
        sys.stderr.write(tail(os.path.join(logs, "mission.log")))
        return None
    with open(summary_path) as f:
        summary = json.load(f)
    sim = sim_counters(os.path.join(logs, "sim.log"))
    if sim:  # the sim's (and the bridge's) own counts, next to what the runner recorded
        summary["sim"] = sim
    bridge = bridge_counters(os.path.join(logs, "bridge.log")) if args.via else None
    if bridge:
        summary["bridge"] = bridge
    if sim or bridge:
        with open(summary_path, "w") as f:
            json.dump(summary, f, indent=2)
    print_table(summary_table(summary))
    segments_table(summary)
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)) or ".", exist_ok=True)
        shutil.copyfile(summary_path, args.json)

    if not args.no_plots:
        try:
            import plots
            written = plots.make_all(out)
            print(f"\n  plots: " + ", ".join(os.path.relpath(p, ROOT) if p.startswith(ROOT) else p
                                            for p in written))
        except Exception as e:  # plots are a bonus; the run's result stands
            say(f"plots failed: {e}")
    print(f"  summary: {summary_path}\n  log:     {os.path.join(out, 'log.csv')}\n")
    return summary


def main():
    args = parse_args()
    if not os.path.isfile(args.mission):
        say(f"mission file {args.mission} not found")
        return 2
    found = find_needed_programs(args)
    if found is None:
        return 3
    mission_bin = found["quadmpc-mission"]
    check = subprocess.run([mission_bin, "--check", args.mission], capture_output=True, text=True)
    if check.returncode != 0:
        sys.stderr.write(check.stderr)
        return 2
    sim_args = subprocess.run([mission_bin, "--print-sim-args", args.mission], capture_output=True,
                              text=True, check=True).stdout.split()
    mission = load_mission(args.mission)
    duration = args.duration or float(mission.get("duration", 0))

    # A domain no other quadmpc run on this machine holds (held until this process ends).
    claim = None if args.domain is not None else dds_domain.claim_domain()
    domain = args.domain if args.domain is not None else claim.domain
    out = os.path.abspath(args.out)
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    for stale in ("summary.json", "log.csv"):
        if os.path.exists(os.path.join(out, stale)):
            os.remove(os.path.join(out, stale))
    os.environ["QUADMPC_DOMAIN"] = str(domain)
    os.environ["QUADMPC_PROFILE"] = args.profile
    mission_argv, service_argv, sim_argv, bridge_argv = command_lines(args, found, sim_args,
                                                                      domain, out)
    say(f"mission {os.path.relpath(args.mission, ROOT)}: {duration:.1f} s of sim time, start pose "
        f"{mission.get('start_pose', 'lying')}, {'real time' if args.realtime else 'lock-step'}; "
        f"DDS domain {domain}, profile {args.profile}")
    say(f"output: {out} (process logs in {logs})")

    children = Children()
    stop_signal = catch_stop_signals()
    try:
        runner = children.start("quadmpc-mission", mission_argv, os.path.join(logs, "mission.log"),
                                stdout_pipe=True)
        if args.fake_robot:
            say("TEST MODE: a fake robot stands in for quadmpc-sim and quadmpc-service")
            children.start("fake_robot", [args.fake_robot, str(domain)],
                           os.path.join(logs, "fake_robot.log"))
        else:
            children.start("quadmpc-service", service_argv, os.path.join(logs, "service.log"))
            if bridge_argv:
                children.start("quadmpc-bridge", bridge_argv, os.path.join(logs, "bridge.log"))
            children.start("quadmpc-sim", sim_argv, os.path.join(logs, "sim.log"))
        mission_code = follow_mission(runner, children, time.monotonic(), stop_signal)
    finally:
        children.stop()
    if mission_code is None:
        mission_code = children.procs[0][1].returncode
    say(f"all processes stopped (mission runner exit status {mission_code})")
    summary = report(args, out, logs)
    if summary is None:
        return 4
    if stop_signal:
        return 130
    if summary.get("fell"):
        say("the robot FELL: " + summary.get("fall_reason", ""))
    return mission_code if mission_code is not None else 4


if __name__ == "__main__":
    sys.exit(main())
