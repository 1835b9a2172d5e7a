#!/usr/bin/env python3
"""Fault test: one bad RobotState or SensorState (or a few) from a second writer mid-trot,
against the real sim, service and mission runner (lock-step, DDS loopback). RobotState
kinds run the service on the ground-truth source, SensorState kinds ("sensor_...") on
the sensors (the default).

  fault_test.py --build BUILD --kind KIND [--count N]

tests/faults/state_injector publishes N corrupted samples under the sim's session at
t = 4 s, each as the sample after the one it just read. Asserted, whatever the kind:
the mission completes, the robot does not fall and keeps walking, the service names the
reason (fault_counters.rejections[REASON] >= N, 'invalid_state' in the faults list) and
keeps answering every real state (the controller is neither frozen nor disabled), and
the sim missed no command. Prints the figures it checked.
"""
import argparse
import os
import subprocess
import sys

from fault_run import ROOT, answer_failures, read_summary, report, run_demo
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import dds_domain  # noqa: E402

# The reason the service's border must give for each kind.
REASON = {
    "stamp_jump": "time_jump", "seq_jump": "seq_jump", "stamp_back": "time_backwards",
    "nan_position": "non_finite", "nan_gyro": "non_finite", "nan_body_rate": "non_finite",
    "nan_tau": "non_finite", "nan_foot_force": "non_finite", "z_high": "position",
    "z_low": "position", "x_far": "position", "not_unit": "bad_quaternion",
    "sensor_stamp_jump": "time_jump", "sensor_seq_jump": "seq_jump",
    "sensor_stamp_back": "time_backwards", "sensor_nan_accel": "non_finite",
    "sensor_nan_gyro": "non_finite", "sensor_nan_q": "non_finite", "sensor_nan_tau": "non_finite",
    "sensor_nan_foot_force": "non_finite", "sensor_not_unit": "bad_quaternion",
    # The gyro is the body rate the controller steps on: 100 rad/s is beyond the state
    # check's angular rate bound (40 rad/s), which the border applies first.
    "sensor_gyro_saturated": "base_speed", "sensor_accel_saturated": "imu",
    "sensor_joint_range": "joint_range",
}
INJECT_AT = 4.0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--kind", required=True, choices=sorted(REASON))
    p.add_argument("--count", type=int, default=1)
    a = p.parse_args()
    build = os.path.abspath(a.build)
    out = os.path.join(build, "faults", f"{a.kind}_x{a.count}")
    os.makedirs(out, exist_ok=True)
    claim = dds_domain.claim_domain()
    injector = subprocess.Popen(
        [os.path.join(build, "tests", "faults", "state_injector"), str(claim.domain), a.kind,
         str(INJECT_AT), str(a.count)],
        stdout=open(os.path.join(out, "injector.log"), "w"), stderr=subprocess.STDOUT)
    try:
        demo = run_demo(build, out, "--domain", str(claim.domain), "--extra-state-readers", "1",
                        "--estimation", "sensors" if a.kind.startswith("sensor_") else "ground_truth")
    finally:
        injector.terminate()
        injector.wait(timeout=10)
    injected = open(os.path.join(out, "injector.log")).read()
    s = read_summary(out, demo)
    if s is None:
        return 1
    run, counters = s.get("run", {}), s.get("fault_counters", {})
    reason = REASON[a.kind]
    rejected = counters.get("rejections", {}).get(reason, 0)
    faults = [f["fault"] for f in s.get("faults", [])]
    print(f"{a.kind} x{a.count}: injector said '{injected.strip().splitlines()[-1] if injected.strip() else ''}'")
    print(f"outcome {s.get('outcome')}, fell {s.get('fell')}, distance {s.get('distance_m'):.2f} m, "
          f"rejections {counters.get('rejections')}, faults {faults}, "
          f"rows without answer {run.get('states_unanswered_in_log')}, "
          f"implausible states at the runner {run.get('states_implausible')}, "
          f"missed commands {s.get('missed_commands')}")
    failures = []
    if f"sent {a.count} of {a.count}" not in injected:
        failures.append("the injector did not send its samples")
    if s.get("outcome") != "completed":
        failures.append(f"outcome {s.get('outcome')}")
    if s.get("fell"):
        failures.append(f"the robot fell: {s.get('fall_reason')}")
    if (s.get("distance_m") or 0) < 0.8:
        failures.append(f"walked only {s.get('distance_m')} m: the controller stopped")
    if rejected < a.count:
        failures.append(f"rejections[{reason}] = {rejected}, expected >= {a.count}")
    if "invalid_state" not in faults:
        failures.append("no invalid_state fault reported")
    # Each real state is answered; the injected ones may take a real state's row.
    return report(failures + answer_failures(s, unanswered_allowed=a.count), demo)


if __name__ == "__main__":
    sys.exit(main())
