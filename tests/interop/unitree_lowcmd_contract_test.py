#!/usr/bin/env python3
"""The unitree-dds contract checked by a client no one here wrote (issue 18): while the
real chain runs a trot through the bridge (clients/demo/demo.py --via unitree-dds: the sim
as the fake Go2-class robot, quadmpc-bridge, quadmpc-service, quadmpc-mission), the C
program tests/interop/unitree_lowcmd_check.c reads rt/lowcmd on Cyclone DDS and checks
every LowCmd_ the bridge sends as unitree_sdk2 builds and checks it: the type's memory
layout, the CRC over that memory, the header, and the motor slots.

  unitree_lowcmd_contract_test.py --build BUILD --checker PATH [--mission FILE]
Passes when the checker passes (its summary line is printed) and the bridge sent commands.
"""
import argparse
import os
import signal
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "clients", "demo"))
import dds_domain  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", required=True)
    p.add_argument("--checker", required=True)
    p.add_argument("--mission", default="missions/test_trot_realtime.yaml")
    a = p.parse_args()
    claim = dds_domain.claim_domain()
    out = os.path.join(os.path.abspath(a.build), "interop", "unitree_lowcmd")
    os.makedirs(out, exist_ok=True)
    checker_log = open(os.path.join(out, "checker.log"), "w")
    checker = subprocess.Popen([a.checker, "--domain", str(claim.domain), "--timeout", "400"],
                               stdout=checker_log, stderr=subprocess.STDOUT)
    demo = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", a.build,
            "--mission", os.path.join(ROOT, a.mission), "--no-plots", "--out", out,
            "--domain", str(claim.domain), "--via", "unitree-dds", "--rt-priority", "10",
            "--bridge-arg=--staleness-timeout=0.1"]
    print("$ " + " ".join(demo), flush=True)
    try:
        run = subprocess.run(demo, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                             timeout=400)
    finally:
        if checker.poll() is None:
            checker.send_signal(signal.SIGTERM)
        checker.wait(timeout=30)
        checker_log.close()
    said = open(os.path.join(out, "checker.log"), errors="replace").read()
    print(said)
    bridge_log = os.path.join(out, "logs", "bridge.log")
    summary = [line for line in open(bridge_log, errors="replace") if "quadmpc-bridge summary" in line] \
        if os.path.exists(bridge_log) else []
    print(summary[-1].strip() if summary else "no bridge summary")
    print(f"demo exit status {run.returncode} (the chain's tracking is closed_loop.trot_via_unitree_dds's)")
    failures = []
    if checker.returncode != 0:
        failures.append(f"the Cyclone checker failed (exit {checker.returncode})")
    if not summary:
        failures.append("the bridge wrote no summary: it never ran")
        print(run.stdout[-3000:])
    for f in failures:
        print("FAIL " + f)
    print("PASS" if not failures else f"{len(failures)} check(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
