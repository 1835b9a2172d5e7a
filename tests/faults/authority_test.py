#!/usr/bin/env python3
"""Fault test: command authority, the e-stop, the lease (dead-man), and kills, stalls and
floods of the participants, with the real quadmpc-sim (lock-step), quadmpc-service and
quadmpc-mission (missions/test_fault_trot.yaml: stand, trot at 0.5 m/s from 2.5 s) on a
domain of their own, tests/faults/operator_probe watching ControllerStatus and RobotState
(and acting as one more operator where a case needs one).

  authority_test.py --build BUILD --case CASE

Cases (each asserts the safe outcome and the counter that shows it; times are sim time):
  two_operators          a teleop (stronger) commands stand while the mission trots: it
                         takes authority, the robot stands, the mission's commands are
                         ignored and counted; the teleop exits: the mission takes over again
  owner_killed           as above, the teleop killed with -9: the mission takes over within
                         the teleop's lease (1 s)
  mission_killed         the only operator killed with -9 mid-trot: the lease lapses within
                         its 2 s, the robot slows to a stand (not damp), lease_expirations 1
  estop_behind_apply_at  an owner schedules a trot 500 s ahead, then an EStop: damp at once,
                         latched (commands ignored) until a clear, then damped until a command
  damp_behind_apply_at   the same owner's damp, itself scheduled 500 s ahead: applied at once
  command_flood          10 kHz GaitCommands for 1 s from a weaker client: all ignored and
                         counted, the mission goes on (no missed command, no fall)
  service_killed         the service killed with -9 mid-trot: the sim's motor watchdog damps
  service_sigstop        the service stopped (SIGSTOP) for 200 ms mid-trot: in lock-step the
                         sim waits for it, so nothing happens: no miss, no watchdog, no
                         stale event, the robot trots on
  sim_restart            the sim killed with -9 mid-trot and started again: the service goes
                         stale (damp), then takes the new session and stands the new robot up
  estop_secure           under the secure profile (material from deploy/secure-init.sh in the
                         case's folder, each program with its role's identity): a monitor
                         identity's EStop writer is refused (nothing latches); the probe, with
                         the teleop identity, engages the e-stop mid-trot: damp at once, latched
                         until its clear
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import dds_domain  # noqa: E402
import demo  # noqa: E402

MISSION = os.path.join(ROOT, "missions", "test_fault_trot.yaml")
STATE = {"passive": 0, "standing_up": 1, "standing": 2, "locomotion": 3, "damp": 5, "fault": 6}
MODE = {"stand": 1, "locomotion": 2, "damp": 4}
SOURCE = {"other": 0, "mission": 1, "teleop": 2}
WALL_LIMIT = 150.0  # s: no case waits longer for anything


class Run:
    """The participants of one case, their logs in `out`, and the probe's lines."""

    def __init__(self, build, out, domain, profile="loopback"):
        self.build, self.out, self.domain = build, out, domain
        self.dds = ["--domain", str(domain), "--profile", profile]
        self.env = dict(os.environ, QUADMPC_PROFILE=profile)
        if profile == "secure":
            self.env["QUADMPC_SECURE_DIR"] = make_secure_material(out)
        self.procs = {}
        self.probe_log = os.path.join(out, "probe.log")

    def program(self, name):
        if name == "quadmpc-teleop":
            path = os.path.join(self.build, "clients", "teleop", name)
            path = path if os.access(path, os.X_OK) else None
        else:
            path = demo.find_program(self.build, name)
        if path is None:
            sys.exit(f"FAIL: {name} is not built")
        return path

    def start(self, name, argv, role=None):
        log = open(os.path.join(self.out, f"{name}.log"), "w")
        env = dict(self.env, QUADMPC_ROLE=role) if role else self.env
        self.procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env)
        return self.procs[name]

    def start_service(self, extra=()):
        self.start("service", [self.program("quadmpc-service"), "--report-period", "0"] + list(extra) + self.dds)

    def start_sim(self, readers, extra=(), name="sim"):
        self.start(name, [self.program("quadmpc-sim"), "--mode", "lockstep", "--start-pose", "lying",
                          "--wait-readers", str(readers), "--status-period", "0"] + list(extra) + self.dds)

    def start_probe(self, t_end, steps=()):
        probe = os.path.join(self.build, "tests", "faults", "operator_probe")
        # An operator: the teleop's identity under the secure profile.
        self.start("probe", [probe, str(self.domain), self.probe_log, str(t_end)] + list(steps), role="teleop")

    def start_mission(self, duration):
        self.start("mission", [self.program("quadmpc-mission"), MISSION, "--out", os.path.join(self.out, "mission"),
                               "--duration", str(duration)] + self.dds)

    def start_teleop(self, words, extra=()):
        self.start("teleop", [self.program("quadmpc-teleop"), "--send"] + list(words) + list(extra) + self.dds)

    def lines(self):
        """The probe's status lines as dicts of numbers (steps and the last line apart)."""
        rows = []
        if not os.path.exists(self.probe_log):
            return rows
        for line in open(self.probe_log):
            if not line.startswith("t="):
                continue
            row = {}
            for word in line.split():
                k, _, v = word.partition("=")
                try:
                    row[k] = int(v, 16) if k == "id" else float(v)
                except ValueError:
                    pass
            rows.append(row)
        return rows

    def now(self):
        rows = self.lines()
        return rows[-1]["t"] if rows else -1.0

    def wait_until(self, what, predicate):
        """Polls the probe's lines until predicate(rows) holds; the first row where it does."""
        deadline = time.time() + WALL_LIMIT
        while time.time() < deadline:
            rows = self.lines()
            hit = predicate(rows)
            if hit is not None:
                return hit
            if self.procs.get("probe") and self.procs["probe"].poll() is not None:
                rows = self.lines()
                return predicate(rows)
            time.sleep(0.02)
        raise TimeoutError(f"waited {WALL_LIMIT} s for {what}")

    def wait_time(self, t):
        return self.wait_until(f"sim time {t}", lambda rows: rows[-1] if rows and rows[-1]["t"] >= t else None)

    def kill(self, name, sig=signal.SIGKILL):
        p = self.procs.get(name)
        if p and p.poll() is None:
            p.send_signal(sig)
            if sig in (signal.SIGKILL, signal.SIGTERM):
                p.wait(timeout=20)

    def wait(self, name, timeout=WALL_LIMIT):
        return self.procs[name].wait(timeout=timeout)

    def stop_all(self):
        for name, p in self.procs.items():
            if p.poll() is None:
                if name != "service":
                    p.send_signal(signal.SIGCONT)
                p.terminate()
        for p in self.procs.values():
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)

    def summary(self):
        path = os.path.join(self.out, "mission", "summary.json")
        return json.load(open(path)) if os.path.exists(path) else {}

    def log(self, name):
        path = os.path.join(self.out, f"{name}.log")
        return open(path).read() if os.path.exists(path) else ""


def make_secure_material(out):
    """A fresh CA, identities and signed grants (deploy/secure-init.sh) in out/secure."""
    secure = os.path.join(out, "secure")
    init = subprocess.run([os.path.join(ROOT, "deploy", "secure-init.sh"), "--force", secure],
                          capture_output=True, text=True, timeout=120)
    if init.returncode != 0:
        sys.exit(f"FAIL: secure init: {init.stderr.strip()}")
    return secure


def first(rows, predicate, after=-1e9):
    for r in rows:
        if r["t"] >= after and predicate(r):
            return r
    return None


class Checks:
    def __init__(self):
        self.failures = []

    def __call__(self, ok, text):
        print(("ok    " if ok else "FAIL  ") + text)
        if not ok:
            self.failures.append(text)


def standard(run, readers=3, duration=6.5, probe_end=None, probe_steps=(), service_extra=(), sim_extra=()):
    run.start_service(service_extra)
    run.start_probe(probe_end if probe_end is not None else duration, probe_steps)
    run.start_mission(duration)
    run.start_sim(readers, sim_extra)


def case_two_operators(run, check, kill):
    # Long enough for a teleop that starts slowly on a loaded machine (--send first reads
    # the bus for up to 4 s of wall time): the mission must outlive it to take over.
    standard(run, duration=60.0)
    run.wait_time(3.5)  # trotting
    run.start_teleop(["mode=stand"], ["--lease", "1", "--keep", "-1" if kill else "3"])
    take = run.wait_until("the teleop's authority",
                          lambda rows: first(rows, lambda r: r["held"] and r["source"] == SOURCE["teleop"]))
    check(True, f"the teleop took authority at t={take['t']:.3f}")
    t_stand = take["t"] + 1.5
    row = run.wait_time(t_stand)
    rows = run.lines()
    held = [r for r in rows if r["t"] >= take["t"] + 0.05 and r["t"] <= t_stand]
    check(all(r["source"] == SOURCE["teleop"] for r in held), "the teleop kept authority (the mission's commands did not take it back)")
    check(row["ignored"] > take["ignored"], f"the mission's commands were ignored and counted ({row['ignored']:.0f})")
    check(row["state"] == STATE["standing"] and abs(row["vx"]) < 0.15,
          f"the robot stands at the teleop's command (state {row['state']:.0f}, vx {row['vx']:.3f})")
    if kill:
        t_gone = run.now()
        run.kill("teleop")
    else:
        run.wait("teleop", timeout=60)
        t_gone = run.now()
    back = run.wait_until("the mission's authority again", lambda rows: first(
        rows, lambda r: r["held"] and r["source"] == SOURCE["mission"], after=t_gone))
    limit = 1.0 + 0.4 if kill else 0.5  # the lease, plus the probe's line period and lag
    check(back["t"] - t_gone <= limit,
          f"the mission took over {back['t'] - t_gone:.3f} s after the teleop {'was killed' if kill else 'left'} (<= {limit})")
    if kill:
        check(back["lapses"] >= 1, f"the teleop's lease lapsed (lease_expirations {back['lapses']:.0f})")
    check(back["changes"] >= 2, f"authority changed twice (authority_changes {back['changes']:.0f})")
    trot = run.wait_until("the trot again", lambda rows: first(rows, lambda r: r["state"] == STATE["locomotion"], after=back["t"]))
    check(trot is not None, "the robot trots again on the mission's command")
    run.wait_time(trot["t"] + 1.0)
    run.kill("mission", signal.SIGTERM)  # the rest of the mission is not part of the case
    run.wait("mission")
    s = run.summary()
    check(s.get("outcome") in ("completed", "interrupted") and not s.get("fell"),
          f"mission {s.get('outcome')}, fell {s.get('fell')}")


def case_mission_killed(run, check):
    standard(run, duration=20.0, probe_end=10.0)
    before = run.wait_time(4.0)
    check(before["state"] == STATE["locomotion"] and before["vx"] > 0.25, f"trotting at {before['vx']:.2f} m/s before the kill")
    t_kill = run.now()
    run.kill("mission")
    expired = run.wait_until("the lease to lapse", lambda rows: first(rows, lambda r: r["lease_expired"], after=t_kill))
    check(expired["t"] - t_kill <= 2.0 + 0.4,
          f"lease lapsed {expired['t'] - t_kill:.3f} s after the kill (lease 2 s, refreshed every 0.1 s)")
    check(expired["lapses"] == 1, f"lease_expirations {expired['lapses']:.0f}")
    end = run.wait_time(expired["t"] + 2.0)
    check(end["state"] == STATE["standing"] and end["mode"] == MODE["stand"],
          f"the robot stands (state {end['state']:.0f}, mode {end['mode']:.0f}), not damp")
    check(abs(end["vx"]) < 0.1 and end["height"] > 0.22, f"still: vx {end['vx']:.3f} m/s, height {end['height']:.3f} m")
    rows = run.lines()
    check(not any(r["state"] in (STATE["damp"], STATE["fault"]) for r in rows if r["t"] > t_kill),
          "never damped or faulted on the way")


def case_estop(run, check):
    steps = ["3.0:cmd,mode=locomotion,gait=trot,vx=0.3,source=teleop,apply_at=+500", "3.0:refresh",
             "3.4:estop", "4.0:cmd,mode=stand,source=teleop", "4.4:clear", "5.0:cmd,mode=stand,source=teleop"]
    standard(run, duration=20.0, probe_end=7.0, probe_steps=steps)
    run.wait("probe", timeout=WALL_LIMIT)
    rows = run.lines()
    owner = first(rows, lambda r: r["held"] and r["source"] == SOURCE["teleop"])
    check(owner is not None and owner["t"] < 3.4, "the probe took authority (teleop) and queued a trot 500 s ahead")
    latched = first(rows, lambda r: r["estop"] == 1)
    check(latched is not None and latched["t"] - 3.4 <= 0.02,
          f"e-stop latched at t={latched['t'] if latched else None} (sent at 3.4)")
    damp = first(rows, lambda r: r["state"] == STATE["damp"], after=3.3)
    check(damp is not None and damp["t"] - 3.4 <= 0.02, f"damping at t={damp['t'] if damp else None}")
    check(all(r["estop"] == 1 and r["state"] == STATE["damp"] for r in rows if 3.45 <= r["t"] < 4.4),
          "latched and damped until the clear (the command at 4.0 did not undo it)")
    at_clear = first(rows, lambda r: r["t"] >= 4.39)
    before_cmd = first(rows, lambda r: r["t"] >= 4.0)
    check(at_clear and before_cmd and at_clear["ignored"] > before_cmd["ignored"] - 1 and at_clear["ignored"] >= 1,
          f"commands while latched ignored and counted ({at_clear['ignored'] if at_clear else None})")
    check(all(r["state"] == STATE["damp"] for r in rows if 4.45 <= r["t"] < 5.0),
          "after the clear still damped, until an operator commands")
    check(all(r["estop"] == 0 for r in rows if r["t"] >= 4.45), "the clear released the latch")
    up = first(rows, lambda r: r["state"] in (STATE["standing_up"], STATE["standing"]), after=5.0)
    check(up is not None, "the next command stands the robot up again")
    last = rows[-1]
    check(last["engaged"] == 1 and last["cleared"] == 1, f"estops_engaged {last['engaged']:.0f}, estops_cleared {last['cleared']:.0f}")


def case_damp(run, check):
    steps = ["3.0:cmd,mode=locomotion,gait=trot,vx=0.3,source=teleop,apply_at=+500", "3.0:refresh",
             "3.4:cmd,mode=damp,source=teleop,apply_at=+500"]
    standard(run, duration=20.0, probe_end=4.5, probe_steps=steps)
    run.wait("probe", timeout=WALL_LIMIT)
    rows = run.lines()
    pre = [r for r in rows if 3.1 <= r["t"] < 3.4]
    check(pre and all(r["state"] == STATE["locomotion"] for r in pre), "the far-future trot waits in the queue (still trotting)")
    damp = first(rows, lambda r: r["mode"] == MODE["damp"] and r["state"] == STATE["damp"], after=3.3)
    check(damp is not None and damp["t"] - 3.4 <= 0.02,
          f"the owner's damp, scheduled 500 s ahead, applied at t={damp['t'] if damp else None} (sent at 3.4)")


def case_flood(run, check):
    standard(run, duration=6.5, probe_steps=["3.0:flood,10000,10000"])
    run.wait("mission")
    run.kill("probe", signal.SIGTERM)
    rows = run.lines()
    s = run.summary()
    flood = re.search(r"flood: (\d+) commands in ([0-9.]+) s", run.log("probe"))
    check(flood is not None, f"the probe flooded: {flood.group(0) if flood else 'no flood line'}")
    last = rows[-1] if rows else {}
    check(last.get("ignored", 0) >= 1000, f"the weaker flood was ignored and counted (commands_ignored {last.get('ignored')})")
    check(s.get("outcome") == "completed" and not s.get("fell"), f"mission {s.get('outcome')}, fell {s.get('fell')}")
    check((s.get("distance_m") or 0) >= 0.8, f"walked {s.get('distance_m')} m")
    check(s.get("missed_commands", 1) == 0, f"the sim missed {s.get('missed_commands')} commands (the loop kept up)")
    check(all(r["source"] == SOURCE["mission"] for r in rows if r["t"] > 3.0 and r["held"]), "the mission kept authority")


def case_estop_secure(run, check):
    steps = ["5.0:estop", "5.5:cmd,mode=stand,source=teleop", "6.0:clear", "6.5:cmd,mode=stand,source=teleop"]
    standard(run, duration=20.0, probe_end=8.0, probe_steps=steps)
    run.wait_time(3.0)  # trotting (the mission trots from 2.5 s)
    publisher = os.path.join(run.build, "tests", "bridge", "bridge_estop_publisher")
    monitor = subprocess.run([publisher, str(run.domain), "engage"], capture_output=True, text=True,
                             timeout=60, env=dict(run.env, QUADMPC_ROLE="monitor"))
    said = " ".join(line for line in (monitor.stdout + monitor.stderr).splitlines() if "estop_publisher" in line)
    t_monitor = run.now()
    check(monitor.returncode == 3 and "cannot create DDS writer on quadmpc/estop" in said
          and "role 'monitor'" in said,
          f"the monitor identity's EStop writer was refused (exit {monitor.returncode}: {said[:300]})")
    check(t_monitor < 5.0, f"the monitor's attempt ended at t={t_monitor:.2f}, before the teleop's e-stop at 5.0")
    run.wait("probe", timeout=WALL_LIMIT)
    rows = run.lines()
    before = [r for r in rows if 3.0 <= r["t"] < 5.0]
    check(before and all(r["estop"] == 0 and r["engaged"] == 0 for r in before)
          and before[-1]["state"] == STATE["locomotion"],
          f"nothing latched before the teleop's e-stop: still trotting at t={before[-1]['t'] if before else None}")
    latched = first(rows, lambda r: r["estop"] == 1)
    check(latched is not None and 5.0 <= latched["t"] <= 5.02,
          f"the teleop identity's e-stop latched at t={latched['t'] if latched else None} (sent at 5.0)")
    damp = first(rows, lambda r: r["state"] == STATE["damp"], after=4.9)
    check(damp is not None and damp["t"] - 5.0 <= 0.02, f"the service damps at t={damp['t'] if damp else None}")
    check(all(r["estop"] == 1 and r["state"] == STATE["damp"] for r in rows if 5.05 <= r["t"] < 6.0),
          "latched and damped until the clear (the stand at 5.5 did not undo it)")
    # The probe acts on the first state at or after 6.0 (its clear reached the service at
    # 6.06 in one run): the release is checked from 6.2 on.
    check(rows and all(r["estop"] == 0 for r in rows if r["t"] >= 6.2), "the teleop's clear released the latch")
    last = rows[-1] if rows else {}
    check(last.get("engaged") == 1 and last.get("cleared") == 1,
          f"estops_engaged {last.get('engaged')}, estops_cleared {last.get('cleared')} (the monitor's not among them)")


def case_service_killed(run, check):
    # The sim waits at most 0.1 s (wall) per state for an answer, then steps on the last
    # command: its motor watchdog (0.05 s of sim time) then damps.
    standard(run, duration=20.0, probe_end=30.0, sim_extra=["--command-timeout", "0.1"])
    before = run.wait_time(4.0)
    check(before["state"] == STATE["locomotion"] and before["watchdog"] == 0, "trotting, no watchdog trip yet")
    t_kill = run.now()
    run.kill("service")
    tripped = run.wait_until("the sim's watchdog", lambda rows: first(rows, lambda r: r["watchdog"] >= 1, after=t_kill))
    # t_kill is the probe's latest line, up to 0.1 s of sim time behind the kill.
    check(tripped["watchdog"] >= 1 and tripped["t"] - t_kill <= 0.4,
          f"the sim's watchdog damped {tripped['t'] - t_kill:.3f} s of sim time after the kill (watchdog_trips {tripped['watchdog']:.0f})")


def case_service_sigstop(run, check):
    standard(run, duration=6.5)
    run.wait_time(4.0)
    service = run.procs["service"]
    service.send_signal(signal.SIGSTOP)
    time.sleep(0.2)
    service.send_signal(signal.SIGCONT)
    run.wait("mission")
    s = run.summary()
    counters = s.get("fault_counters", {})
    rows = run.lines()
    last = rows[-1] if rows else {}
    check(s.get("outcome") == "completed" and not s.get("fell"), f"mission {s.get('outcome')}, fell {s.get('fell')}")
    check((s.get("distance_m") or 0) >= 0.8, f"walked {s.get('distance_m')} m")
    check(s.get("missed_commands", 1) == 0 and s.get("watchdog_trips", 1) == 0,
          f"the lock-step sim waited: missed {s.get('missed_commands')}, watchdog {s.get('watchdog_trips')}")
    check(counters.get("stale_state_events", 1) == 0, f"no stale event (stale_state_events {counters.get('stale_state_events')})")
    check(last.get("lapses", 1) == 0, f"no lease lapsed (sim time stood still): {last.get('lapses')}")


def case_sim_restart(run, check):
    steps = ["0.5:cmd,mode=stand,source=teleop", "0.5:refresh", "2.5:cmd,mode=locomotion,gait=trot,vx=0.3,source=teleop"]
    run.start_service(["--stale-timeout", "1"])
    run.start_probe(60.0, steps)
    run.start_sim(2)
    trot = run.wait_until("the trot", lambda rows: first(rows, lambda r: r["state"] == STATE["locomotion"]))
    before = run.wait_time(trot["t"] + 1.0)
    check(before["state"] == STATE["locomotion"], f"trotting on the probe's command (t={before['t']:.3f})")
    run.kill("sim")
    stale = run.wait_until("damping while the sim is gone", lambda rows: first(
        rows, lambda r: r["state"] == STATE["damp"], after=before["t"]))
    check(stale is not None, "the service damped while no state came")
    time.sleep(1.5)
    n_before = len(run.lines())
    run.start_sim(2, name="sim2")
    up = run.wait_until("the new robot standing", lambda rows: first(
        rows[n_before:], lambda r: r["state"] in (STATE["standing"], STATE["locomotion"]) and r["t"] < 3.0 and r["height"] > 0.22))
    check(up is not None, f"the service took the new session and stood the new robot up (t={up['t'] if up else None})")
    check("sim restarted" in run.log("service"), "the service logged the restart")


CASES = {
    "two_operators": lambda r, c: case_two_operators(r, c, kill=False),
    "owner_killed": lambda r, c: case_two_operators(r, c, kill=True),
    "mission_killed": case_mission_killed,
    "estop_behind_apply_at": case_estop,
    "damp_behind_apply_at": case_damp,
    "command_flood": case_flood,
    "service_killed": case_service_killed,
    "service_sigstop": case_service_sigstop,
    "sim_restart": case_sim_restart,
    "estop_secure": case_estop_secure,
}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--case", required=True, choices=sorted(CASES))
    a = p.parse_args()
    build = os.path.abspath(a.build)
    out = os.path.join(build, "faults", "authority_" + a.case)
    os.makedirs(out, exist_ok=True)
    claim = dds_domain.claim_domain()
    run = Run(build, out, claim.domain, "secure" if a.case.endswith("_secure") else "loopback")
    check = Checks()
    started = time.time()
    try:
        CASES[a.case](run, check)
    except (TimeoutError, subprocess.TimeoutExpired) as e:
        check(False, f"timed out: {e}")
    finally:
        run.stop_all()
    print(f"{a.case}: {time.time() - started:.1f} s wall, logs in {out}")
    if check.failures:
        for name in ("service", "probe"):
            print(f"--- {name}.log (tail)\n" + run.log(name)[-2500:])
        print(f"FAIL: {len(check.failures)} check(s)")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
