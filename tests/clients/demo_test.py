#!/usr/bin/python3
"""The demo front end (clients/demo/demo.py) end to end, with the fake robot standing in
for quadmpc-sim + quadmpc-service: outputs written, every child process gone afterwards
(also after Ctrl-C), a plain message when programs are missing, relative paths from
another directory, the log of a program that dies at start, the per-command table, and
the sweep (clients/demo/sweep.py) on the domain it is given.

    demo_test.py BUILD_DIR FAKE_ROBOT
"""
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import dds_domain  # noqa: E402
import demo  # noqa: E402
DEMO = os.path.join(ROOT, "clients", "demo", "demo.py")
BUILD = FAKE = None


def processes_with(text):
    """pids of processes whose command line contains `text` (not this one)."""
    out = subprocess.run(["pgrep", "-f", text], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out if int(p) != os.getpid()]


class DemoTest(unittest.TestCase):
    def run_demo(self, out, extra, domain):
        argv = ["/usr/bin/python3", DEMO, "--build", BUILD, "--fake-robot", FAKE, "--out", out,
                "--domain", str(domain)] + extra
        return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                cwd=ROOT)

    def test_short_mission_writes_everything_and_leaves_no_process(self):
        claim = dds_domain.claim_domain()  # held until the test ends
        domain = claim.domain
        with tempfile.TemporaryDirectory() as out:
            copy = os.path.join(out, "copy", "summary_copy.json")
            proc = self.run_demo(out, ["--mission", os.path.join(ROOT, "missions", "test_trot_forward.yaml"),
                                       "--duration", "6", "--json", copy], domain)
            text, _ = proc.communicate(timeout=120)
            self.assertEqual(proc.returncode, 0, text)
            summary = json.load(open(os.path.join(out, "summary.json")))
            self.assertFalse(summary["fell"])
            self.assertAlmostEqual(summary["mission_duration_s"], 6.0)
            self.assertEqual(json.load(open(copy)), summary)
            for name in ("log.csv", "path.png", "velocity.png", "height_attitude.png", "forces_gait.png",
                         "solve_time.png", "estimation.png", "logs/mission.log"):
                path = os.path.join(out, name)
                self.assertTrue(os.path.isfile(path) and os.path.getsize(path) > 0, name)
            self.assertIn("quadmpc demo summary", text)
            self.assertIn("MPC solve p50 / p99 / max", text)
            self.assertIn("TEST MODE", text)  # never pretends to be the real robot
            # The fake robot's estimate is the state it answers (ground-truth mode): no error.
            # (The real service's figures, by source, are checked in tests/closed_loop.)
            e = summary["estimation"]
            self.assertEqual(e["source"], "ground_truth")
            self.assertGreater(e["samples"], 0)
            for key in ("velocity_rms_error", "xy_drift_per_m", "height_rms_error", "yaw_drift_deg",
                        "contact_delay_ms", "false_contacts"):
                self.assertEqual(e[key], 0, key)
            self.assertIn("estimation (ground_truth)  velocity RMS 0.000 m/s, xy drift 0.00 % of", text)
            time.sleep(0.2)
            self.assertEqual(processes_with(f"fake_robot {domain}"), [], "fake robot left behind")
            self.assertEqual(processes_with(f"--domain {domain} --profile loopback"), [], "runner left behind")

    def test_ctrl_c_stops_every_process(self):
        claim = dds_domain.claim_domain()  # held until the test ends
        domain = claim.domain
        with tempfile.TemporaryDirectory() as out:
            proc = self.run_demo(out, ["--no-plots"], domain)
            # Wait until the mission runs (its progress shows up), then Ctrl-C.
            deadline = time.monotonic() + 60
            seen = ""
            while time.monotonic() < deadline:
                line = proc.stdout.readline()
                seen += line
                if line.startswith("t ") and "/ 36.0 s" in line:
                    break
            self.assertIn("/ 36.0 s", seen)
            self.assertTrue(processes_with(f"fake_robot {domain}"), "the fake robot should be running")
            proc.send_signal(signal.SIGINT)
            rest, _ = proc.communicate(timeout=30)
            self.assertEqual(proc.returncode, 130, seen + rest)
            self.assertIn("stopping everything", rest)
            time.sleep(0.2)
            self.assertEqual(processes_with(f"fake_robot {domain}"), [])
            self.assertEqual(processes_with(f"--domain {domain} --profile loopback"), [])

    def test_missing_programs_are_named(self):
        with tempfile.TemporaryDirectory() as empty:
            proc = subprocess.run(["/usr/bin/python3", DEMO, "--build", empty, "--out", empty],
                                  capture_output=True, text=True, timeout=60)
            self.assertEqual(proc.returncode, 3)
            for name in ("quadmpc-sim", "quadmpc-service", "quadmpc-mission"):
                self.assertIn(name, proc.stderr)
            self.assertIn("nothing was started", proc.stderr)

    def test_relative_paths_from_another_directory(self):
        # The programs run in the repository root; a mission and an output directory given
        # relative to where the demo was started must still be found there.
        claim = dds_domain.claim_domain()  # held until the test ends
        with tempfile.TemporaryDirectory() as cwd:
            shutil.copy(os.path.join(ROOT, "missions", "test_trot_forward.yaml"), os.path.join(cwd, "mine.yaml"))
            proc = subprocess.run(["/usr/bin/python3", DEMO, "--build", BUILD, "--fake-robot", FAKE,
                                   "--mission", "mine.yaml", "--out", "out", "--duration", "2", "--no-plots",
                                   "--domain", str(claim.domain)],
                                  cwd=cwd, capture_output=True, text=True, timeout=120)
            self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
            summary = json.load(open(os.path.join(cwd, "out", "summary.json")))
            self.assertAlmostEqual(summary["mission_duration_s"], 2.0)

    def test_a_program_that_dies_at_start_shows_its_log(self):
        # A build tree whose service fails at start (and whose sim just waits): the demo
        # names the program and shows the end of its own log, logs/service.log.
        claim = dds_domain.claim_domain()  # held until the test ends
        with tempfile.TemporaryDirectory() as tmp:
            build, out = os.path.join(tmp, "build"), os.path.join(tmp, "out")
            stubs = {"quadmpc-service": "echo 'stub service: no settings file' >&2; exit 7",
                     "quadmpc-sim": f"exec sleep {300 + claim.domain}"}  # a command line of its own
            for name, body in stubs.items():
                path = demo.program_path(build, name)
                os.makedirs(os.path.dirname(path))
                with open(path, "w") as f:
                    f.write("#!/bin/sh\n" + body + "\n")
                os.chmod(path, 0o755)
            mission_bin = demo.program_path(build, "quadmpc-mission")
            os.makedirs(os.path.dirname(mission_bin))
            os.symlink(demo.program_path(BUILD, "quadmpc-mission"), mission_bin)
            proc = subprocess.run(["/usr/bin/python3", DEMO, "--build", build, "--out", out, "--no-plots",
                                   "--domain", str(claim.domain)],
                                  capture_output=True, text=True, timeout=120)
            self.assertNotEqual(proc.returncode, 0)
            self.assertIn("quadmpc-service exited early with status 7", proc.stderr)
            self.assertIn("stub service: no settings file", proc.stderr)
            self.assertIn("no settings file", open(os.path.join(out, "logs", "service.log")).read())
            time.sleep(0.2)
            self.assertEqual(processes_with(f"sleep {300 + claim.domain}"), [], "sim stub left behind")

    def test_estimation_line_has_the_six_figures(self):
        e = {"source": "sensors", "samples": 100, "velocity_rms_error": 0.0234, "xy_drift_per_m": 0.0061,
             "distance_walked_m": 12.47, "height_rms_error": 0.0042, "yaw_drift_deg": -1.234,
             "contact_delay_ms": 5.5, "contact_delay_max_ms": 12.0, "false_contacts": 3}
        self.assertEqual(demo.estimation_line(e),
                         "velocity RMS 0.023 m/s, xy drift 0.61 % of 12.5 m, height RMS 0.0042 m, "
                         "yaw drift -1.23 deg, touchdown delay 5.5 ms (max 12.0), false contacts 3")
        self.assertEqual(demo.estimation_line({"samples": 0}), "-")
        self.assertEqual(demo.estimation_line(None), "-")
        rows = dict(demo.summary_table({"estimation": e}))
        self.assertIn("estimation (sensors)", rows)

    def test_gait_shown_only_for_locomotion(self):
        # A stand or sit command still carries the last gait sent; the tables show "-" there.
        def segment(mode, gait):
            return {"t_start": 0.0, "t_end": 1.0, "mode": mode, "gait": gait, "cmd_vx": 0.0, "cmd_vy": 0.0,
                    "cmd_yaw_rate": 0.0, "mean_vx": 0.0, "mean_vy": 0.0, "mean_yaw_rate": 0.0,
                    "mean_height": 0.28}
        text = io.StringIO()
        demo.segments_table({"segments": [segment("stand", "trot"), segment("locomotion", "bound"),
                                          segment("sit", "trot")]}, out=text)
        rows = [line.split() for line in text.getvalue().splitlines() if line.startswith("    0.0")]
        self.assertEqual([(r[1], r[2]) for r in rows], [("stand", "-"), ("locomotion", "bound"), ("sit", "-")])
        self.assertIn("gait -", demo.progress_line({"mode": "sit", "gait": "trot"}))
        self.assertIn("gait trot", demo.progress_line({"mode": "locomotion", "gait": "trot"}))

    def test_sweep_runs_on_the_domain_given(self):
        claim = dds_domain.claim_domain()  # held until the test ends
        with tempfile.TemporaryDirectory() as out:
            proc = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "clients", "demo", "sweep.py"),
                                   "--build", BUILD, "--fake-robot", FAKE, "--kinds", "speed", "--gaits", "trot",
                                   "--speeds", "0.5", "--trot-fast-speeds", "",
                                   "--domain", str(claim.domain), "--out", out],
                                  capture_output=True, text=True, timeout=120)
            self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
            cells = json.load(open(os.path.join(out, "sweep.json")))["cells"]
            self.assertEqual([(r["kind"], r["gait"], r["value"], r["goal"]) for r in cells],
                             [("speed", "trot", 0.5, "steady")])
            # The table names the cell's row and column.
            table = open(os.path.join(out, "sweep.md")).read()
            self.assertIn("| gait | 0.5 |", table)
            self.assertIn("| trot | ", table)
            # The runner's command line, first line of its log.
            first = open(os.path.join(out, "speed_trot_0.5", "logs", "mission.log")).readline()
            self.assertIn(f"--domain {claim.domain} ", first)

    def test_drive_without_a_terminal_says_so(self):
        proc = subprocess.run([os.path.join(ROOT, "clients", "demo", "drive.sh"), BUILD],
                              stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=30)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("needs a terminal", proc.stderr)


if __name__ == "__main__":
    BUILD, FAKE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])  # some tests run elsewhere
    unittest.main(argv=sys.argv[:1], verbosity=2)
