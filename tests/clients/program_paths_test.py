#!/usr/bin/python3
"""The programs are where ./quadmpc and demo.py look for them (build/<subdir>/<name>,
never searched for): for each NAME=PATH from CMake ($<TARGET_FILE:NAME>), demo.py's
program_path and `./quadmpc path NAME` (which clients/demo/drive.sh uses) give PATH.

    program_paths_test.py BUILD_DIR NAME=PATH...
"""
import os
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import demo  # noqa: E402
BUILD = None
TARGETS = {}


class ProgramPathsTest(unittest.TestCase):
    def test_front_door_knows_every_program(self):
        for name, path in TARGETS.items():
            out = subprocess.run([os.path.join(ROOT, "quadmpc"), "path", name], capture_output=True, text=True,
                                 env=dict(os.environ, QUADMPC_BUILD_DIR=BUILD), timeout=30)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertEqual(os.path.realpath(out.stdout.strip()), os.path.realpath(path), name)

    def test_demo_knows_its_programs(self):
        for name in (n for n in demo.PROGRAMS if n in TARGETS):  # the sim is optional
            self.assertEqual(os.path.realpath(demo.program_path(BUILD, name)), os.path.realpath(TARGETS[name]))

    def test_unknown_program_is_an_error(self):
        out = subprocess.run([os.path.join(ROOT, "quadmpc"), "path", "quadmpc-nonesuch"], capture_output=True,
                             text=True, env=dict(os.environ, QUADMPC_BUILD_DIR=BUILD), timeout=30)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("no program 'quadmpc-nonesuch'", out.stderr)


if __name__ == "__main__":
    BUILD = sys.argv[1]
    TARGETS = dict(arg.split("=", 1) for arg in sys.argv[2:])
    unittest.main(argv=sys.argv[:1], verbosity=2)
