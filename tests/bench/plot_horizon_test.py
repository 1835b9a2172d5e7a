#!/usr/bin/env python3
"""bench/mpc/plot_horizon.py on a hand-written Google Benchmark JSON fixture
(tests/bench/data/horizon_sweep_fixture.json): the records have exactly the required
fields and the values of the median aggregate (not the mean) in ms; single runs give
their median; other benchmarks are ignored; an errored sweep point gives no record and
exit status 1; the ratio and the fastest pair are computed from the medians.
Python 3 standard library only (the PNG is checked only when matplotlib is there)."""

import importlib.util
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "bench", "mpc", "plot_horizon.py")
FIXTURE = os.path.join(HERE, "data", "horizon_sweep_fixture.json")

spec = importlib.util.spec_from_file_location("plot_horizon", SCRIPT)
plot_horizon = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot_horizon)

REQUIRED = {"formulation", "solver", "gait", "horizon_s", "N", "n_vars", "n_constraints",
            "build_ms_median", "solve_ms_median", "solve_ms_p90", "iterations"}


def load_fixture():
    with open(FIXTURE) as f:
        return plot_horizon.load(json.load(f))


def by_key(records):
    return {(r["gait"], r["formulation"], r["solver"], r["horizon_s"]): r for r in records}


class ConvertTest(unittest.TestCase):
    def test_records_have_exactly_the_required_fields(self):
        records, _, _ = load_fixture()
        self.assertEqual(len(records), 3)
        for r in records:
            self.assertEqual(set(r), REQUIRED)
            self.assertIsInstance(r["N"], int)
            self.assertIsInstance(r["n_vars"], int)
            self.assertIsInstance(r["n_constraints"], int)
            self.assertIsInstance(r["horizon_s"], float)

    def test_median_aggregate_in_milliseconds(self):
        records, _, extras = load_fixture()
        r = by_key(records)[("trot", "condensed", "dual_active_set", 1.0)]
        self.assertEqual(r["N"], 33)
        self.assertEqual(r["n_vars"], 198)
        self.assertEqual(r["n_constraints"], 264)
        self.assertAlmostEqual(r["build_ms_median"], 0.100)
        self.assertAlmostEqual(r["solve_ms_median"], 0.250)
        self.assertAlmostEqual(r["solve_ms_p90"], 0.400)
        self.assertAlmostEqual(r["iterations"], 2.0)
        a = by_key(records)[("trot", "sparse_all_legs", "admm", 1.0)]
        self.assertAlmostEqual(a["solve_ms_median"], 17.5)
        self.assertAlmostEqual(a["iterations"], 584.5)
        e = extras[("trot", "sparse_all_legs", "admm", 1.0)]
        self.assertEqual(e["failures"], 2)   # mean 0.4 over 5 repetitions
        self.assertEqual(e["ticks"], 30)
        self.assertAlmostEqual(e["solve_ms_stddev"], 0.9)
        self.assertAlmostEqual(e["cpu_share"], 0.5)
        self.assertAlmostEqual(e["tick_cpu_ms"], 10.0)
        self.assertAlmostEqual(e["force_diff_N"], 1.25)
        self.assertIsNone(extras[("trot", "condensed", "dual_active_set", 1.0)]["cpu_share"])

    def test_single_runs_give_their_median(self):
        records, _, _ = load_fixture()
        r = by_key(records)[("stand", "sparse_stance", "riccati_ipm", 0.45)]
        self.assertEqual(r["N"], 15)
        self.assertAlmostEqual(r["build_ms_median"], 0.020)
        self.assertAlmostEqual(r["solve_ms_median"], 0.300)
        self.assertAlmostEqual(r["solve_ms_p90"], 0.390)
        self.assertAlmostEqual(r["iterations"], 8.0)

    def test_errors_and_other_benchmarks(self):
        records, errors, _ = load_fixture()
        self.assertEqual(len(errors), 1)
        self.assertIn("condensed/solver:admm/T:1.5", errors[0][0])
        self.assertEqual(errors[0][1], "warm-up solve failed")
        self.assertFalse(any(r["gait"] == "stand" and r["solver"] == "admm" for r in records))

    def test_ratio_and_fastest(self):
        records, _, _ = load_fixture()
        ratios = plot_horizon.ratios_at(records, "trot", 1.0)
        self.assertAlmostEqual(ratios["sparse_all_legs+admm / condensed+dual_active_set"], 70.0)
        fastest = plot_horizon.fastest_per_horizon(records, "trot")
        self.assertEqual(len(fastest), 1)
        self.assertEqual(plot_horizon.pair_name(fastest[0][1]), "condensed+dual_active_set")

    def test_unknown_formulation_is_an_error(self):
        doc = {"benchmarks": [{"name": "HorizonSweep/gait:trot/formulation:dense/solver:x/T:1",
                               "run_name": "HorizonSweep/gait:trot/formulation:dense/solver:x/T:1",
                               "run_type": "iteration", "N": 33}]}
        with self.assertRaisesRegex(ValueError, "unknown formulation 'dense'"):
            plot_horizon.load(doc)

    def test_command_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            out_json = os.path.join(tmp, "sub", "mpc_horizon.json")
            png = os.path.join(tmp, "mpc_horizon.png")
            have_mpl = importlib.util.find_spec("matplotlib") is not None
            cmd = [sys.executable, SCRIPT, FIXTURE, "--json-out", out_json, "--png", png]
            if not have_mpl:
                cmd.append("--no-plot")
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            self.assertEqual(p.returncode, 1, p.stderr)  # the fixture holds an error
            self.assertIn("ratio at T = 1.0 s, sparse_all_legs+admm / condensed+dual_active_set: 70.0x",
                          p.stdout)
            self.assertIn("T 1.00 s (N 33): condensed+dual_active_set", p.stdout)
            self.assertIn("ERROR HorizonSweep/gait:stand/formulation:condensed", p.stdout)
            self.assertIn("2 of 30 ticks FAILED  forces off the reference by up to 1.25 N", p.stdout)
            with open(out_json) as f:
                written = json.load(f)
            self.assertIsInstance(written, list)
            self.assertEqual(len(written), 3)
            self.assertEqual(set(written[0]), REQUIRED)
            self.assertEqual(written[0]["gait"], "trot")  # trot first
            if have_mpl:
                with open(png, "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
