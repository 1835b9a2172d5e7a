#!/usr/bin/env python3
"""Fault test of the robot bridge (issue 18): the real quadmpc-sim as a fake A1 on loopback
UDP, quadmpc-bridge, quadmpc-service and quadmpc-mission, in real time, trotting
(missions/test_trot_realtime.yaml). Mid-trot, in this order:

1. corrupt UDP packets to the bridge (891 random bytes: bad CRC; 100 and 1500 bytes: wrong
   size) and to the fake robot (730 random bytes, 50 bytes, and LowCmds with a valid CRC
   but Kp 1e6): each dropped and counted by kind, the robot still trotting;
2. out-of-range JointCommands from a second writer (tests/bridge/command_injector.cc):
   NaN and negative kp dropped (rejected, counted exactly), q_des 10 rad and tau 200 N·m
   clamped (counted);
3. the service killed (SIGKILL): the fake robot receives the bridge's damping command
   within the staleness timeout (20 ms) plus MARGIN_S (scheduling on a loaded machine);
4. an EStop (tests/bridge/estop_publisher.cc) latches the bridge's e-stop mode until an
   EStop clears it (counted);
5. the bridge killed: the fake robot's own motor watchdog damps (a watchdog trip).
Throughout, tests/bridge/bridge_status_listener reads quadmpc/bridge_status over DDS, and
the status the bridge publishes must tell the same story as what was injected: the
packet and command counters move by exactly the injected counts, the mode turns stale
after the service's kill, e-stop on the EStop and waiting after its clear.

  bridge_faults_test.py --build BUILD [--margin-ms 30]
Prints every figure it checks; on a failure, the end of each process log.
"""
import argparse
import os
import random
import re
import signal
import socket
import struct
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import dds_domain  # noqa: E402
from demo import DEFAULT_RT_PRIORITY, bridge_ports, realtime_refusal, recorder_priority  # noqa: E402

MISSION = os.path.join(ROOT, "missions", "test_trot_realtime.yaml")
STALENESS_S = 0.020
SIM_STATUS = re.compile(r"quadmpc-sim t=(\S+) s .* watchdog=(\d+)")
BRIDGE_STATUS = re.compile(r"quadmpc-bridge mode=(\S+) states=(\d+) dropped\(size/crc/flag\)=(\d+)/(\d+)/(\d+) "
                           r"commands=(\d+) \(rejected (\d+), clamped (\d+)\) clamps\(q/qd/tau/gain\)=(\d+)/(\d+)/(\d+)/(\d+)")
BRIDGE_ESTOP = re.compile(r"quadmpc-bridge mode=(\S+) .* estops=(\d+)")
DAMPING = re.compile(r"damping command received at wall ([0-9.]+)")
MEASURED = {}  # figures run_faults hands to main
DDS_MODE_BOUND_S = 0.5  # status at 10 Hz, plus scheduling on a loaded machine
ROBOT_PORT = re.compile(r"a1-udp: LowCmds (\d+), dropped (\d+) \(size (\d+), crc (\d+), flag (\d+), range (\d+)\)")


def unitree_crc32(data):
    """CRC32 of Unitree's SDKs over len(data)/4 little-endian words (poly 0x04C11DB7,
    init 0xFFFFFFFF, no final xor)."""
    crc = 0xFFFFFFFF
    for (word,) in struct.iter_unpack("<I", data):
        crc ^= word
        for _ in range(32):
            crc = ((crc << 1) ^ 0x04C11DB7) & 0xFFFFFFFF if crc & 0x80000000 else (crc << 1) & 0xFFFFFFFF
    return crc


def out_of_range_low_cmd():
    """A well-formed A1 LowCmd (730 bytes, level 0xff, valid CRC) with motor 0's Kp = 1e6."""
    cmd = bytearray(730)
    cmd[0] = 0xFF
    cmd[10] = 0x0A                                # motorCmd[0].mode
    struct.pack_into("<f", cmd, 10 + 1 + 12, 1e6)  # motorCmd[0].Kp
    struct.pack_into("<I", cmd, 726, unitree_crc32(bytes(cmd[:724])))
    return bytes(cmd)


def last_match(path, pattern):
    try:
        with open(path, errors="replace") as f:
            found = pattern.findall(f.read())
    except OSError:
        return None
    return found[-1] if found else None


def dds_status(logs):
    """The BridgeStatus samples the listener took: dicts of wall (float), mode, session
    (str) and the counters (int)."""
    rows = []
    try:
        lines = open(os.path.join(logs, "bridge_status_dds.log"), errors="replace").readlines()
    except OSError:
        return rows
    for line in lines:
        row = dict(word.split("=", 1) for word in line.split() if "=" in word)
        if "mode" not in row or "wall" not in row:
            continue
        for key, value in row.items():
            if key not in ("mode", "session"):
                row[key] = float(value) if key == "wall" else int(value)
        rows.append(row)
    return rows


def last_before(rows, wall):
    earlier = [r for r in rows if r["wall"] < wall]
    return earlier[-1] if earlier else None


def wait_sim_time(log, t, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        m = last_match(log, SIM_STATUS)
        if m and float(m[0]) >= t:
            return float(m[0])
        time.sleep(0.05)
    return None


def inject_udp(bridge_port, robot_port):
    rng = random.Random(18)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for _ in range(10):
        s.sendto(bytes(rng.getrandbits(8) for _ in range(891)), ("127.0.0.1", bridge_port))
        s.sendto(bytes(100), ("127.0.0.1", bridge_port))
        s.sendto(bytes(rng.getrandbits(8) for _ in range(1500)), ("127.0.0.1", bridge_port))
        s.sendto(bytes(rng.getrandbits(8) for _ in range(730)), ("127.0.0.1", robot_port))
        s.sendto(bytes(50), ("127.0.0.1", robot_port))
        s.sendto(out_of_range_low_cmd(), ("127.0.0.1", robot_port))
        time.sleep(0.01)
    s.close()


def start(name, argv, logs, env):
    log = open(os.path.join(logs, name + ".log"), "w")
    return subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT, env=env,
                            start_new_session=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--build", required=True)
    p.add_argument("--margin-ms", type=float, default=30.0)
    a = p.parse_args()
    claim = dds_domain.claim_domain()
    domain = claim.domain
    robot_port, bridge_port = bridge_ports(domain)
    out = os.path.join(a.build, "closed_loop", "bridge_faults")
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    env = dict(os.environ, QUADMPC_DOMAIN=str(domain), QUADMPC_PROFILE="loopback")
    dds = ["--domain", str(domain), "--profile", "loopback"]
    # The demo's real-time scheduling where permitted: the timings below are the loop's,
    # not how long a loaded machine keeps a default-scheduler program waiting (on the
    # default scheduler beside other tests the kill was damped after 130-176 ms).
    refusal = realtime_refusal(DEFAULT_RT_PRIORITY)
    rt = [] if refusal else ["--rt-priority", str(DEFAULT_RT_PRIORITY), "--mlockall"]
    rt_recorder = [] if refusal else ["--rt-priority", str(recorder_priority(DEFAULT_RT_PRIORITY))]
    print(f"info scheduling: {'default (' + refusal + ')' if refusal else ' '.join(rt)}", flush=True)
    b = lambda sub, name: os.path.join(a.build, sub, name)  # noqa: E731
    sim_args = subprocess.run([b("clients/mission", "quadmpc-mission"), "--print-sim-args", MISSION],
                              capture_output=True, text=True, check=True).stdout.split()
    procs = {
        "status": start("status_listener", [os.path.join(a.build, "tests", "bridge", "bridge_status_listener"),
                                            str(domain), os.path.join(logs, "bridge_status_dds.log")], logs, env),
        "mission": start("mission", [b("clients/mission", "quadmpc-mission"), MISSION, "--out", out,
                                     "--duration", "30"] + dds + rt_recorder, logs, env),
        "service": start("service", [b("service/node", "quadmpc-service"), "--realtime",
                                     "--report-period", "0"] + dds + rt, logs, env),
        "bridge": start("bridge", [b("bridge", "quadmpc-bridge"), "--robot-address", "127.0.0.1",
                                   "--robot-port", str(robot_port), "--local-address", "127.0.0.1",
                                   "--local-port", str(bridge_port), "--print-period", "0.2"] + dds + rt,
                        logs, env),
        "sim": start("sim", [b("sim/node", "quadmpc-sim"), "--mode", "realtime"] + sim_args + dds +
                     ["--wait-readers", "1", "--status-period", "0.1", "--robot-interface", "a1-udp",
                      "--a1-address", "127.0.0.1", "--a1-port", str(robot_port)] + rt, logs, env),
    }
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text, flush=True)
        if not ok:
            failures.append(text)

    try:
        run_faults(a, procs, logs, domain, robot_port, bridge_port, check)
    finally:
        for proc in procs.values():
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGINT)
        for proc in procs.values():
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.kill(proc.pid, signal.SIGKILL)
    robot = last_match(os.path.join(logs, "sim.log"), ROBOT_PORT)
    check(robot is not None and int(robot[2]) >= 10 and int(robot[3]) >= 10 and int(robot[5]) == 10,
          f"fake robot dropped LowCmds (size {robot and robot[2]} >= 10, crc {robot and robot[3]} >= 10, "
          f"range {robot and robot[5]} == 10: the injected ones, none from the bridge)")
    trips = last_match(os.path.join(logs, "sim.log"), re.compile(r"watchdog trips (\d+)"))
    before = MEASURED.get("trips_before_bridge_kill")
    check(trips is not None and before is not None and int(trips) >= before + 1,
          f"bridge killed: the fake robot's watchdog tripped (trips {before} -> {trips})")
    if failures:
        for name in ("sim", "bridge", "service", "mission"):
            path = os.path.join(logs, name + ".log")
            print(f"--- {name}.log (tail)\n" + "".join(open(path, errors="replace").readlines()[-12:]))
    return 1 if failures else 0


def run_faults(a, procs, logs, domain, robot_port, bridge_port, check):
    sim_log, bridge_log = os.path.join(logs, "sim.log"), os.path.join(logs, "bridge.log")
    t = wait_sim_time(sim_log, 5.0, 120)
    check(t is not None, f"trotting through the bridge: sim time {t} >= 5 s")
    if t is None:
        return
    before = last_match(bridge_log, BRIDGE_STATUS)
    injected_at = time.time()
    inject_udp(bridge_port, robot_port)
    # At the recorder's priority where the loop runs SCHED_FIFO (starved for 10 s once beside it).
    chrt = [] if realtime_refusal(DEFAULT_RT_PRIORITY) else ["chrt", "-f", str(recorder_priority(DEFAULT_RT_PRIORITY))]
    injector = subprocess.run(chrt + [os.path.join(a.build, "tests", "bridge", "bridge_command_injector"),
                                      str(domain), "5"], capture_output=True, text=True, timeout=60)
    check(injector.returncode == 0, f"command injector: {injector.stdout.strip()} {injector.stderr.strip()}")
    time.sleep(0.6)
    status = last_match(bridge_log, BRIDGE_STATUS)
    # Controlling, not necessarily active at this instant: beside two CPU hogs the service
    # stalls past the 20 ms staleness now and then (a stale trip, then a quick resume).
    check(status is not None and int(status[5]) > 1000,
          f"bridge passing commands: {status and status[5]} commands, mode {status and status[0]}")
    if status:
        size, crc, flag, rejected, clamped = (int(x) for x in (status[2], status[3], status[4], status[6], status[7]))
        check(size == 20 and crc == 10 and flag == 0,
              f"bridge dropped packets: wrong size {size} == 20, bad CRC {crc} == 10, bad flag {flag} == 0")
        rejected_before = int(before[6]) if before else 0
        check(rejected - rejected_before == 10,
              f"bridge rejected commands (NaN, negative kp) {rejected} - {rejected_before} == 10")
        q_clamps = int(status[8]) - (int(before[8]) if before else 0)
        tau_clamps = int(status[10]) - (int(before[10]) if before else 0)
        check(q_clamps >= 5 and tau_clamps >= 5,
              f"bridge clamped the injected commands: q_des clamps +{q_clamps} >= 5, tau_ff clamps "
              f"+{tau_clamps} >= 5 ({clamped} commands clamped in all)")
    check_dds_counters(logs, injected_at, check)
    sim_status = last_match(sim_log, SIM_STATUS)
    print(f"info fake robot watchdog trips while the bridge runs: {sim_status and sim_status[1]} "
          f"(0 unless the OS holds the bridge up for 0.25 s)", flush=True)
    trips = last_match(bridge_log, re.compile(r"stale_trips=(\d+)"))
    print(f"info stale trips before the kill (OS stalls of the service): {trips}", flush=True)
    killed_at = time.time()
    os.kill(procs["service"].pid, signal.SIGKILL)
    after = []
    deadline = time.monotonic() + 3.0  # the fake robot may be slow to read it; the stamp is the kernel's
    while not after and time.monotonic() < deadline:
        time.sleep(0.1)
        damping = [float(x) for x in DAMPING.findall(open(sim_log, errors="replace").read())]
        after = [x - killed_at for x in damping if x > killed_at]
    bound = STALENESS_S + a.margin_ms / 1e3
    check(bool(after) and after[0] <= bound,
          f"service killed: damping arrived at the fake robot "
          f"{'%.1f' % (after[0] * 1e3) if after else None} ms after the kill <= {bound * 1e3:.0f} ms "
          f"(staleness 20 ms + margin)")
    check_dds_stale(logs, killed_at, check)
    check_estop(a, domain, bridge_log, logs, check)
    time.sleep(0.2)
    sim_status = last_match(sim_log, SIM_STATUS)
    MEASURED["trips_before_bridge_kill"] = int(sim_status[1]) if sim_status else None
    os.kill(procs["bridge"].pid, signal.SIGKILL)
    time.sleep(0.8)


def check_dds_counters(logs, injected_at, check):
    """quadmpc/bridge_status over DDS: the counters moved by the injected counts."""
    rows = dds_status(logs)
    before, after = last_before(rows, injected_at), rows[-1] if rows else None
    check(before is not None and after is not None and after["wall"] > injected_at,
          f"bridge_status over DDS: {len(rows)} samples, one before and one after the injections")
    if before is None or after is None:
        return
    delta = {k: after[k] - before[k] for k in ("wrong_size", "bad_crc", "bad_flag", "rejected",
                                                "position_clamps", "torque_clamps", "states", "sent")}
    check(delta["wrong_size"] == 20 and delta["bad_crc"] == 10 and delta["bad_flag"] == 0,
          f"bridge_status: packets_wrong_size +{delta['wrong_size']} == 20, packets_bad_crc "
          f"+{delta['bad_crc']} == 10, packets_bad_flag +{delta['bad_flag']} == 0")
    check(delta["rejected"] == 10, f"bridge_status: commands_rejected +{delta['rejected']} == 10")
    check(delta["position_clamps"] >= 5 and delta["torque_clamps"] >= 5,
          f"bridge_status: position_clamps +{delta['position_clamps']} >= 5, torque_clamps "
          f"+{delta['torque_clamps']} >= 5")
    check(delta["states"] > 0 and delta["sent"] > 0 and after["seq"] > before["seq"]
          and after["session"] == before["session"] and after["dry_run"] == 0,
          f"bridge_status: states +{delta['states']}, commands sent +{delta['sent']}, seq "
          f"{before['seq']} -> {after['seq']}, one session {after['session']}, not a dry run")


def check_dds_stale(logs, killed_at, check):
    """quadmpc/bridge_status over DDS: stale (damping) soon after the service's kill."""
    time.sleep(DDS_MODE_BOUND_S + 0.2)
    rows = dds_status(logs)
    before = last_before(rows, killed_at)
    stale = [r for r in rows if r["wall"] > killed_at and r["mode"] == "stale"]
    after = stale[0]["wall"] - killed_at if stale else None
    check(before is not None and bool(stale) and after <= DDS_MODE_BOUND_S
          and stale[0]["stale_trips"] == before["stale_trips"] + 1,
          f"bridge_status: mode stale {'%.3f' % after if stale else None} s after the kill "
          f"<= {DDS_MODE_BOUND_S} s, stale_trips {before and before['stale_trips']} -> "
          f"{stale[0]['stale_trips'] if stale else None}")


def check_estop(a, domain, bridge_log, logs, check):
    """An EStop latches the bridge's e-stop mode (damping) until an EStop clears it; the
    status over DDS says so."""
    publisher = os.path.join(a.build, "tests", "bridge", "bridge_estop_publisher")
    for action, modes in (("engage", ("e-stop",)), ("clear", ("waiting",))):
        run = subprocess.run([publisher, str(domain), action], capture_output=True, text=True, timeout=60)
        time.sleep(0.5)
        status = last_match(bridge_log, BRIDGE_ESTOP)
        check(run.returncode == 0 and status is not None and status[0] in modes,
              f"EStop {action}: bridge mode {status and status[0]} in {modes}, e-stops "
              f"{status and status[1]} ({run.stdout.strip()}{run.stderr.strip()})")
        rows = dds_status(logs)
        dds_mode = rows[-1]["mode"] if rows else None
        check(dds_mode == ("estop" if action == "engage" else "waiting"),
              f"EStop {action}: bridge_status over DDS says mode {dds_mode}, e-stops "
              f"{rows[-1]['estops'] if rows else None}")
    status = last_match(bridge_log, BRIDGE_ESTOP)
    check(status is not None and status[1] == "1", f"e-stop engagements counted: {status and status[1]} == 1")


if __name__ == "__main__":
    sys.exit(main())
