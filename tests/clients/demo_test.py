#!/usr/bin/python3
"""The demo front end (clients/demo/demo.py) end to end, with the fake robot standing in
for quadmpc-sim + quadmpc-service: outputs written, every child process gone afterwards
(also after Ctrl-C), and a plain message when programs are missing.

    demo_test.py BUILD_DIR FAKE_ROBOT
"""
import json
import os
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
                         "solve_time.png", "logs/mission.log"):
                path = os.path.join(out, name)
                self.assertTrue(os.path.isfile(path) and os.path.getsize(path) > 0, name)
            self.assertIn("quadmpc demo summary", text)
            self.assertIn("MPC solve p50 / p99 / max", text)
            self.assertIn("TEST MODE", text)  # never pretends to be the real robot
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

    def test_drive_without_a_terminal_says_so(self):
        proc = subprocess.run([os.path.join(ROOT, "clients", "demo", "drive.sh"), BUILD],
                              stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=30)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("needs a terminal", proc.stderr)


if __name__ == "__main__":
    BUILD, FAKE = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1], verbosity=2)
