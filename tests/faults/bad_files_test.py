#!/usr/bin/python3
"""Runs each file-reading program on each bad file of tests/data/bad_files and checks
that it refuses it: the exit code (2 for a bad file, 3 for a problem the chosen QP
solver cannot take) and a substring of the message on stderr, and that it never aborts
or runs on (a timeout is a failure).

  bad_files_test.py --data DIR --qp BIN [--service BIN] [--sim BIN] [--mission BIN]

Programs not given are skipped (the DDS ones are not built without Fast DDS).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

TIMEOUT_S = 60


def qp_cases(data):
    qp = os.path.join(data, "qp")
    d = lambda name: os.path.join(qp, name)
    return [
        # name, arguments, exit code, substrings of stderr
        ("qp huge declared size", ["solve", d("huge_declared_size"), "--solver", "admm"], 2,
         ["huge_declared_size/P.mtx:3: n = 100000000 needs about 20000 MB", "above the memory budget"]),
        ("qp count beyond the file", ["solve", d("count_beyond_file")], 2,
         ["count_beyond_file/P.mtx:5: expected 50000000 entries, found 2 (end of file)"]),
        ("qp array beyond the file", ["solve", d("array_beyond_file")], 2,
         ["array_beyond_file/q.mtx:5: expected 100000000 values, found 2 (end of file)"]),
        ("qp nan in P", ["solve", d("nan_in_P"), "--solver", "admm"], 2,
         ["nan_in_P/P.mtx:4: value 'nan' at (2, 2) is not finite (P, q and A must be finite)"]),
        ("qp inf in q", ["solve", d("inf_in_q")], 2,
         ["inf_in_q/q.mtx:4: value 'inf' at (2, 1) is not finite"]),
        ("qp overflow in A", ["solve", d("overflow_in_A")], 2,
         ["overflow_in_A/A.mtx:3: value '1e400' at (1, 1) is not finite"]),
        ("qp nan in u", ["solve", d("nan_in_u")], 2,
         ["nan_in_u/u.mtx:3: value 'NaN' at (1, 1) is not finite (l and u may be +-inf, never NaN)"]),
        ("qp indefinite P, admm", ["solve", d("indefinite_P"), "--solver", "admm"], 2,
         ["indefinite_P/P.mtx: P is not positive semidefinite", "1 negative eigenvalue"]),
        ("qp indefinite P, dual active set", ["solve", d("indefinite_P")], 2,
         ["P is not positive semidefinite"]),
        ("qp non-UTF-8 byte, json", ["solve", d("non_utf8"), "--json"], 2,
         ["non_utf8/P.mtx:4: bad value '1"]),
        ("qp not a directory", ["solve", d("nan_in_P") + "/P.mtx"], 2, ["P.mtx: is not a directory"]),
        ("qp no such directory", ["solve", d("absent")], 2, ["absent: no such directory"]),
    ]


def write_dense_too_large(directory, n=60000):
    """An 800 KB problem whose dense form needs 86 GB: diagonal P, q = 1."""
    with open(os.path.join(directory, "P.mtx"), "w") as f:
        f.write("%%%%MatrixMarket matrix coordinate real general\n%d %d %d\n" % (n, n, n))
        f.writelines("%d %d 1\n" % (i, i) for i in range(1, n + 1))
    with open(os.path.join(directory, "q.mtx"), "w") as f:
        f.write("%%%%MatrixMarket matrix array real general\n%d 1\n" % n)
        f.write("1\n" * n)


def service_cases(data):
    s = lambda name: os.path.join(data, "service", name)
    u = lambda name: os.path.join(data, "urdf", name)
    return [
        ("service config is a directory", ["--config", os.path.join(data, "service")], 2,
         ["is a directory, not a YAML file"]),
        ("service stand_kp 5000", ["--config", s("stand_kp_5000.yaml")], 2,
         ["stand_kp_5000.yaml:3: gains.stand_kp[1] must be in [0, 1000], got 5000"]),
        ("service torque_limit 1000", ["--config", s("torque_limit_1000.yaml")], 2,
         ["torque_limit_1000.yaml:3: gains.torque_limit must be in (0, 33.5], got 1000"]),
        ("service max_speed 1e300", ["--config", s("max_speed_1e300.yaml")], 2,
         ["max_speed_1e300.yaml:3: state_check.max_speed must be in (0, 20], got 1e+300"]),
        ("service duplicate key", ["--config", s("duplicate_key.yaml")], 2,
         ["duplicate_key.yaml:4: duplicate key 'gains.damp_kd' (first at line 3)"]),
        ("service range error has a line", ["--config", s("horizon_zero.yaml")], 2,
         ["horizon_zero.yaml:3: mpc.horizon_steps must be in [1, 200], got 0"]),
        ("service unknown solver", ["--solver", "bogus"], 2, ["mpc.solver must be one of"]),
    ] + [("service " + name, ["--model", u(name + ".urdf")], 2, [message])
         for name, message in URDF_MESSAGES]


def sim_cases(data):
    s = lambda name: os.path.join(data, "sim", name)
    u = lambda name: os.path.join(data, "urdf", name)
    return [
        ("sim config is a directory", ["--config", os.path.join(data, "sim")], 2,
         ["is a directory, not a sim config file"]),
        ("sim duplicate key", ["--config", s("duplicate_key.yaml")], 2,
         ["duplicate_key.yaml:4: duplicate key 'rate' (first at line 2)"]),
        ("sim push 1e9 N in the file", ["--config", s("push_huge.yaml")], 2,
         ["push_huge.yaml:3: pushes[0] force |(0, 1e+09, 0)| = 1e+09 N must be <= 1000 N"]),
        ("sim push 1e9 N on the command line", ["--push", "t=1,fx=1e9"], 2,
         ["pushes[0] force |(1e+09, 0, 0)| = 1e+09 N must be <= 1000 N"]),
        ("sim range error has a line", ["--config", s("rate_negative.yaml")], 2,
         ["rate_negative.yaml:4: rate must be in (0, 10000] Hz, got -5"]),
        ("sim type error has a line", ["--config", s("rate_not_a_number.yaml")], 2,
         ["rate_not_a_number.yaml:1: key 'rate': expected a number, got 'fast'"]),
    ] + [("sim " + name, ["--urdf", u(name + ".urdf")], 2, [message])
         for name, message in URDF_MESSAGES]


def mission_cases(data):
    m = lambda name: os.path.join(data, "mission", name)
    return [
        ("mission duplicate key in a command", [m("duplicate_key.yaml"), "--check"], 2,
         ["duplicate_key.yaml:4: field 'vx': duplicate key in a command (first at line 4)"]),
        ("mission duplicate top-level key", [m("duplicate_top_key.yaml"), "--check"], 2,
         ["duplicate_top_key.yaml:2: field 'duration': duplicate key in the mission (first at line 1)"]),
        ("mission push 1e9 N", [m("push_huge.yaml"), "--print-sim-args"], 2,
         ["push_huge.yaml:5: field 'fx, fy, fz': |force| = 1e+09 N must be <= 1000 N"]),
        ("mission push 100 s", [m("push_long.yaml"), "--check"], 2,
         ["push_long.yaml:5: field 'duration': must be <= 10 s, got 100"]),
        ("mission commands: empty", [m("missing_commands.yaml"), "--check"], 2,
         ["missing_commands.yaml:3: field 'commands': missing: at least one command"]),
        ("mission is a directory", [os.path.join(data, "mission"), "--check"], 2,
         ["is a directory, not a mission file"]),
    ]


# The shared URDF loader's messages: the service and the sim print the same.
URDF_MESSAGES = [
    ("trunk_ixx_nan", "Inertial: inertia element ixx is not a valid double"),
    ("trunk_ixx_inf", "Inertial: inertia element ixx is not a valid double"),
    ("trunk_mass_nan", "Inertial: mass [nan] is not a float"),
    ("trunk_ixx_negative", "link 'trunk' has inertia (ixx -5, iyy 0.0377999, izz 0.0456542, "
                           "ixy -3.66e-05, ixz -6.11e-05, iyz -2.75e-05) that is not positive definite"),
    ("trunk_products", "link 'trunk' has inertia (ixx 0.0158533, iyy 0.0377999, izz 0.0456542, "
                       "ixy 0.03, ixz 0, iyz 0) that is not positive definite"),
    ("trunk_triangle", "that violates the triangle inequality"),
    ("calf_mass_negative", "link 'FR_calf' has mass -0.166 (must be finite and >= 0)"),
    ("hip_mass_zero_inertia", "link 'FR_hip' has mass 0 but inertia"),
    ("hip_massless", "leg body 'FR_hip' of joint 'FR_hip_joint' has no mass"),
]


def run_case(program, name, arguments, want_rc, substrings, env, check_json=False):
    try:
        p = subprocess.run([program] + arguments, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=TIMEOUT_S, env=env)
    except subprocess.TimeoutExpired:
        return "ran on for %d s instead of refusing the file" % TIMEOUT_S
    stderr = p.stderr.decode("utf-8", "replace")
    problems = []
    if p.returncode != want_rc:
        problems.append("exit code %d, expected %d" % (p.returncode, want_rc))
    for s in substrings:
        if s not in stderr:
            problems.append("stderr lacks %r" % s)
    if check_json:
        try:
            out = json.loads(p.stdout.decode("utf-8"))
            if out.get("status") != "invalid_input" or "error" not in out:
                problems.append("JSON without status invalid_input and error: %r" % out)
        except ValueError as e:
            problems.append("stdout is not one JSON object (%s): %r" % (e, p.stdout[:200]))
    if problems:
        return "; ".join(problems) + "\n      stderr: " + stderr.strip()[:600]
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", required=True)
    parser.add_argument("--qp", required=True)
    parser.add_argument("--service")
    parser.add_argument("--sim")
    parser.add_argument("--mission")
    args = parser.parse_args()
    env = dict(os.environ)
    # Should a program get as far as DDS, keep it on loopback in the test domain range.
    env.update({"QUADMPC_DOMAIN": "186", "QUADMPC_PROFILE": "loopback"})

    failures = 0
    total = 0

    def check(program, name, arguments, rc, substrings, check_json=False):
        nonlocal failures, total
        total += 1
        problem = run_case(program, name, arguments, rc, substrings, env, check_json)
        print("%-4s %s" % ("ok" if problem is None else "FAIL", name))
        if problem is not None:
            failures += 1
            print("      " + problem)

    for name, arguments, rc, substrings in qp_cases(args.data):
        check(args.qp, name, arguments, rc, substrings, check_json="--json" in arguments)
    with tempfile.TemporaryDirectory(prefix="quadmpc_bad_files_") as big:
        write_dense_too_large(big)
        # 60000 variables: the dense solver refuses it without allocating; admm solves it.
        check(args.qp, "qp n = 60000, dual active set", ["solve", big, "--solver", "dual_active_set"], 3,
              ["the dense form of this problem (n = 60000, m = 0) needs about 86400 MB",
               "admm solves it sparse"])
        check(args.qp, "qp n = 60000, admm", ["solve", big, "--solver", "admm"], 0, [])
    for program, cases in ((args.service, service_cases), (args.sim, sim_cases),
                           (args.mission, mission_cases)):
        if not program:
            continue
        for name, arguments, rc, substrings in cases(args.data):
            check(program, name, arguments, rc, substrings)
    print("%d of %d bad-file cases failed" % (failures, total) if failures else
          "all %d bad-file cases refused as expected" % total)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
