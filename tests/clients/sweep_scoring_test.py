#!/usr/bin/python3
"""The capability matrix's scoring (clients/demo/sweep.py) on hand-made logs: the window's
metrics, and each goal's pass/fail at and beyond its bound.

    sweep_scoring_test.py
"""
import csv
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "clients", "demo"))
import sweep  # noqa: E402

COLUMNS = ("t", "z", "target_height", "roll_deg", "pitch_deg", "vx", "vy", "yaw_rate")


def write_log(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(rows)


def steady_record(**over):
    r = {"fell": False, "outcome": "completed", "max_roll_deg": 5.0, "max_pitch_deg": 5.0,
         "height_error_m": -0.01, "velocity_error": 0.05}
    r.update(over)
    return r


class SweepScoringTest(unittest.TestCase):
    def test_window_metrics_use_only_the_window(self):
        with tempfile.TemporaryDirectory() as d:
            log = os.path.join(d, "log.csv")
            # Outside the window [1, 2]: a 40 deg roll and a sag that must not count.
            write_log(log, [(0.5, 0.10, 0.28, 40, 0, 0, 0, 0),
                            (1.0, 0.27, 0.28, -3, 2, 0.9, 0.1, 0.0),
                            (2.0, 0.25, 0.28, 1, -6, 1.1, -0.1, 0.2),
                            (2.5, 0.10, 0.28, 40, 40, 0, 0, 0)])
            m = sweep.window_metrics(log, (1.0, 2.0), (1.0, 0.0, 0.0))
        self.assertEqual(m["samples"], 2)
        self.assertAlmostEqual(m["max_roll_deg"], 3.0)
        self.assertAlmostEqual(m["max_pitch_deg"], 6.0)
        self.assertAlmostEqual(m["height_error_m"], -0.02)
        self.assertAlmostEqual(m["mean_vx"], 1.0)
        # Mean velocity on target; the mean yaw rate 0.1 rad/s against the 0.5 floor: 20 %.
        self.assertAlmostEqual(m["velocity_error"], 0.2)
        self.assertAlmostEqual(m["yaw_rate_rms"], (0.2 ** 2 / 2) ** 0.5)

    def test_steady_goal_bounds(self):
        trot = sweep.Cell("speed", "trot", 1.0, [], 9.0, (5, 9), "steady")
        bound = sweep.Cell("speed", "bound", 1.0, [], 9.0, (5, 9), "steady")
        self.assertEqual(sweep.goal_failures(trot, steady_record()), [])
        self.assertEqual(sweep.goal_failures(trot, steady_record(max_pitch_deg=12)), ["pitch"])
        self.assertEqual(sweep.goal_failures(bound, steady_record(max_pitch_deg=12)), [])
        self.assertEqual(sweep.goal_failures(bound, steady_record(max_pitch_deg=16)), ["pitch"])
        self.assertEqual(sweep.goal_failures(trot, steady_record(max_roll_deg=10.5, height_error_m=0.03,
                                                                 velocity_error=0.11)),
                         ["roll", "height", "velocity"])
        self.assertEqual(sweep.goal_failures(trot, steady_record(fell=True)), ["fell"])
        # A run that did not complete is no result, whatever its numbers.
        self.assertEqual(sweep.goal_failures(trot, steady_record(outcome="state_stopped")),
                         ["run state_stopped"])

    def test_no_fall_goal_ignores_attitude_and_speed_goals_depend_on_speed(self):
        push = sweep.Cell("push", "trot N12", 30, [], 8.0, (5, 8), "no_fall")
        self.assertEqual(sweep.goal_failures(push, steady_record(max_roll_deg=30)), [])
        self.assertEqual(sweep.steady_goal("walk", 1.5), "steady")
        self.assertEqual(sweep.steady_goal("walk", 2.0), "info")
        self.assertEqual(sweep.steady_goal("trot", 2.0), "steady")
        self.assertEqual(sweep.steady_goal("trot", 3.0), "no_fall")

    def test_long_horizon_is_held_to_what_n12_survived(self):
        class Args:
            horizons, pushes, forward_pushes, push_duration = [12, 40], [30, 50], [], 0.1
        cells = sweep.push_cells(Args)
        names = [c.name for c in cells]
        records = [{"cell": n, "fell": n in ("push_lateral_n12_50", "push_lateral_n40_30",
                                             "push_lateral_n40_50"),
                    "goal": c.goal, "failed": []} for n, c in zip(names, cells)]
        sweep.settle_horizon_goals(cells, records)
        by = {r["cell"]: r for r in records}
        self.assertEqual(by["push_lateral_n40_30"]["goal"], "no_fall")  # <= 40 N*s: the goal
        self.assertEqual(by["push_lateral_n12_50"]["goal"], "info")
        self.assertEqual(by["push_lateral_n40_50"]["goal"], "info")  # N = 12 fell too


if __name__ == "__main__":
    unittest.main(verbosity=2)
