#!/usr/bin/env python3
"""Tracking on the state estimate vs on the ground truth (issue 16): the demo mission and
every lock-step mission of tests/closed_loop/CMakeLists.txt, each run with the controller
stepping on the sensors' estimate (the default) and on the sim's ground truth, lock-step,
and the tracking errors of the two compared (ratio sensors / ground truth).

  /usr/bin/python3 bench/estimation/tracking.py [--build build] [--out out/bench/estimation]
      [--seeds 1,2,3] [--missions demo,turn,...] [--config CONFIG.yaml] [--jobs 2] [--reuse]

Per mission: the RMS tracking errors of the summary (vx, vy, yaw rate, height; the trunk's
true motion against the command, after each command's settling window) and the max tilt
(max of max roll, max pitch). A quantity passes when sensors <= RATIO x ground truth +
FLOOR: the floor judges quantities that are about 0 on both runs (the vy error of a
forward trot, the tilt of a stand), where a ratio of two small numbers says nothing.
The quantities the mission's closed_loop test checks are marked `*`; the issue's
criterion is on them, the others are shown as well.

--seeds: one sensors run per sim sensor seed (sensor_seed in a generated sim YAML, on top
of the mission's own sim config); the ground-truth run does not depend on the seed and
runs once. Lock-step runs repeat bit for bit for a binary and seed: the spread comes from
the seeds. --jobs N: N runs at a time (each demo claims its own DDS domain and writes its
own directory). A progress line per run on stderr. A run whose command lease (wall
clock) lapsed mid-mission, its runner starved on a loaded machine, is run again (up to 3
times): the robot slowed to a stand says nothing about the estimate.

Writes OUT/tracking.json and OUT/tracking.md. A measurement, not a test: the exit status
is 0 unless a run wrote no summary (closed_loop.estimation_vs_truth is the test).
"""
import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RATIO = 1.25
LAPSE = re.compile(r"\[service\] lease .* lapsed at t=(\S+)")
ATTEMPTS = 3  # runs of one job whose command lease lapsed (a starved runner) are repeated
# quantity -> (summary key or None for the tilt, label, absolute floor added to the bound).
# The floors: what a near-zero error may grow by without failing; the near-zero ones
# measured (a bound's vy and yaw rate, a pronk's, a stand's tilt) grew by up to 0.003 m/s,
# 0.003 rad/s and 0.4 deg from ground truth to the sensors. The test
# (tests/closed_loop/estimation_vs_truth_test.py) uses the same.
QUANTITIES = {
    "vx": ("vx_rms_error", "vx RMS m/s", 0.005),
    "vy": ("vy_rms_error", "vy RMS m/s", 0.005),
    "yaw_rate": ("yaw_rate_rms_error", "yaw rate RMS rad/s", 0.01),
    "height": ("height_rms_error", "height RMS m", 0.0005),
    "tilt": (None, "max tilt deg", 0.5),
}
# name -> (mission file, extra demo flags, the quantities its closed_loop test checks).
# As in tests/closed_loop/CMakeLists.txt; the demo mission is the demo's default.
MISSIONS = {
    "demo": ("missions/demo.yaml", [], ["vx", "vy", "yaw_rate", "height", "tilt"]),
    "stand_hold": ("missions/test_stand_hold.yaml", [], ["height", "tilt"]),
    "trot_in_place": ("missions/test_trot_in_place.yaml", [], []),
    "trot_forward": ("missions/test_trot_forward.yaml", [], ["vx"]),
    "trot_platform": ("missions/test_trot_forward.yaml",
                      ["--sim-config", "tests/closed_loop/data/platform_2cm.yaml"], ["vx"]),
    "trot_forward_riccati_ipm": ("missions/test_trot_forward.yaml",
                                 ["--formulation", "sparse_stance", "--solver", "riccati_ipm"], ["vx"]),
    "turn": ("missions/test_turn.yaml", [], ["yaw_rate"]),
    "sidestep": ("missions/test_sidestep.yaml", [], ["vy"]),
    "gait_sequence": ("missions/test_gait_sequence.yaml", [], ["tilt"]),
    "bound": ("missions/test_bound.yaml", [], ["tilt"]),
    "pace_periods": ("missions/test_pace_periods.yaml", [], []),
    "push": ("missions/test_push.yaml", [], []),
    "trot_fast": ("missions/test_trot_fast.yaml", [], ["vx"]),
    "push_strong": ("missions/test_push_strong.yaml", [], []),
    "pronk": ("missions/test_pronk.yaml", [], ["vx", "height", "tilt"]),
    "gallop": ("missions/test_gallop.yaml", [], ["vx", "height", "tilt"]),
}


def value(summary, quantity):
    key = QUANTITIES[quantity][0]
    if key is None:
        return max(summary.get("max_roll_deg") or 0.0, summary.get("max_pitch_deg") or 0.0)
    return summary.get(key)


def split_sim_config(flags):
    """(flags without --sim-config, the sim config path or None)."""
    if "--sim-config" in flags:
        i = flags.index("--sim-config")
        return flags[:i] + flags[i + 2:], os.path.join(ROOT, flags[i + 1])
    return list(flags), None


def seeded_sim_config(out, mission, sim_config, seed):
    """A sim YAML: the mission's own (if any) with sensor_seed SEED."""
    path = os.path.join(out, "sim-config", f"{mission}-seed-{seed}.yaml")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    text = open(sim_config).read().rstrip("\n") + "\n" if sim_config else ""
    with open(path, "w") as f:
        f.write(text + f"sensor_seed: {seed}\n")
    return path


def run(a, job):
    """One demo run; returns the job with its summary (or an error) and wall time."""
    mission, source, seed = job["mission"], job["source"], job["seed"]
    file, flags, _ = MISSIONS[mission]
    flags, sim_config = split_sim_config(flags)
    if source == "sensors":
        sim_config = seeded_sim_config(a.out, mission, sim_config, seed)
    out = os.path.join(a.out, "runs", f"{mission}-{source}" + (f"-{seed}" if source == "sensors" else ""))
    argv = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", a.build,
            "--mission", os.path.join(ROOT, file), "--estimation", source, "--no-plots", "--out", out] + flags
    if sim_config:
        argv += ["--sim-config", sim_config]
    if a.config:
        argv += ["--config", a.config]
    summary_file = os.path.join(out, "summary.json")
    start = time.monotonic()
    job = dict(job, out=out, lapsed_attempts=0)
    if a.reuse and os.path.isfile(summary_file):
        return dict(job, summary=json.load(open(summary_file)), wall_s=0.0)
    for _ in range(ATTEMPTS):
        if os.path.exists(summary_file):
            os.remove(summary_file)
        done = subprocess.run(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if not os.path.isfile(summary_file):
            job["error"] = f"no summary (demo exit {done.returncode}): {done.stdout[-1500:]}"
            break
        job["summary"] = json.load(open(summary_file))
        if not lease_lapsed(out, job["summary"]):
            break
        job["lapsed_attempts"] += 1
    job["wall_s"] = time.monotonic() - start
    return job


def lease_lapsed(out, summary):
    """The service's command lease (wall clock) lapsed before the mission's end: the mission
    runner was starved on a loaded machine and the robot slowed to a stand, so the run says
    nothing about the estimate."""
    try:
        text = open(os.path.join(out, "logs", "service.log"), errors="replace").read()
    except OSError:
        return False
    return any(float(t) < summary.get("mission_duration_s", 0.0) for t in LAPSE.findall(text))


def judge(truth, runs, quantity):
    """Ratio per seed and pass/fail against RATIO x truth + floor."""
    floor = QUANTITIES[quantity][2]
    t = value(truth, quantity)
    rows = []
    for s in runs:
        v = value(s, quantity)
        if t is None or v is None:
            rows.append({"sensors": v, "ratio": None, "ok": None})
            continue
        rows.append({"sensors": v, "ratio": v / t if t > 0 else None, "ok": v <= RATIO * t + floor,
                     "over_ratio": t <= 0 or v > RATIO * t})
    return {"ground_truth": t, "floor": floor, "bound": None if t is None else RATIO * t + floor,
            "seeds": rows}


def cell(q):
    """Markdown/console cell: ratio range over the seeds, '!' over the bound, '(f)' over the
    ratio but within the floor."""
    ratios = [r["ratio"] for r in q["seeds"] if r["ratio"] is not None]
    if not ratios:
        return "n/a"
    text = f"{min(ratios):.2f}" if len(ratios) == 1 else f"{min(ratios):.2f}-{max(ratios):.2f}"
    if any(r["ok"] is False for r in q["seeds"]):
        return text + " !"
    if any(r.get("over_ratio") for r in q["seeds"]):
        return text + " (f)"
    return text


def table(results, seeds):
    head = ["mission", "fell (gt / sensors)"] + [QUANTITIES[q][1] + " gt → sensors, ratio" for q in QUANTITIES]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for mission, r in results.items():
        cols = [mission, f"{r['ground_truth_fell']} / {'/'.join(str(f) for f in r['sensors_fell'])}"]
        for q in QUANTITIES:
            j = r["quantities"][q]
            vals = [x["sensors"] for x in j["seeds"] if x["sensors"] is not None]
            if j["ground_truth"] is None or not vals:
                cols.append("n/a")
                continue
            mark = "*" if q in MISSIONS[mission][2] else ""
            cols.append(f"{mark}{j['ground_truth']:.4g} → {sum(vals) / len(vals):.4g}, {cell(j)}")
        lines.append("| " + " | ".join(cols) + " |")
    floors = ", ".join(f"{QUANTITIES[q][1]} {QUANTITIES[q][2]:g}" for q in QUANTITIES)
    lines += ["", f"Sensor seeds {','.join(map(str, seeds))}; sensors value = mean over the seeds, ratio = "
              f"min-max over the seeds. `*` the quantity the mission's test checks. A quantity passes "
              f"when sensors <= {RATIO:g} x ground truth + floor ({floors}); `!` a seed over that bound, "
              f"`(f)` over {RATIO:g}x but within the floor."]
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "bench", "estimation"))
    p.add_argument("--seeds", default="1,2,3", help="comma-separated sensor seeds (default 1,2,3)")
    p.add_argument("--missions", default=",".join(MISSIONS), help="comma-separated, of: " + ", ".join(MISSIONS))
    p.add_argument("--config", help="service config for every run (default deploy/config/a1.yaml)")
    p.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    p.add_argument("--reuse", action="store_true",
                   help="take the summaries already in OUT/runs (re-judge, no run) where there are")
    a = p.parse_args()
    a.build, a.out = os.path.abspath(a.build), os.path.abspath(a.out)
    if a.config:
        a.config = os.path.abspath(a.config)
    seeds = [int(x) for x in a.seeds.split(",")]
    missions = a.missions.split(",")
    unknown = [m for m in missions if m not in MISSIONS]
    if unknown:
        sys.exit(f"unknown mission(s) {', '.join(unknown)}; known: {', '.join(MISSIONS)}")
    os.makedirs(a.out, exist_ok=True)
    jobs = []
    for m in missions:
        jobs.append({"mission": m, "source": "ground_truth", "seed": None})
        jobs += [{"mission": m, "source": "sensors", "seed": s} for s in seeds]
    done = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = [pool.submit(run, a, j) for j in jobs]
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            j = f.result()
            s = j.get("summary") or {}
            if j.get("lapsed_attempts"):
                print(f"[bench] {j['mission']} {j['source']} {j['seed']}: command lease lapsed in "
                      f"{j['lapsed_attempts']} attempt(s) (a starved runner), "
                      + ("run again" if j["lapsed_attempts"] < ATTEMPTS else "kept as is"),
                      file=sys.stderr, flush=True)
            state = j.get("error", "no summary") if not s else (
                f"fell {s.get('fell')}, vx {s.get('vx_rms_error') or 0:.4f} vy {s.get('vy_rms_error') or 0:.4f} "
                f"yaw {s.get('yaw_rate_rms_error') or 0:.4f} z {s.get('height_rms_error') or 0:.4f} "
                f"tilt {value(s, 'tilt'):.2f}")
            print(f"[bench] {n}/{len(jobs)} {j['mission']} {j['source']}"
                  + (f" seed {j['seed']}" if j["seed"] else "") + f" ({j['wall_s']:.0f} s): {state}",
                  file=sys.stderr, flush=True)
            done[(j["mission"], j["source"], j["seed"])] = j
    errors = [j for j in done.values() if "error" in j]
    results = {}
    for m in missions:
        truth = done[(m, "ground_truth", None)].get("summary")
        runs = [done[(m, "sensors", s)].get("summary") for s in seeds]
        if truth is None or any(r is None for r in runs):
            continue
        results[m] = {"checked": MISSIONS[m][2], "ground_truth_fell": truth.get("fell"),
                      "sensors_fell": [r.get("fell") for r in runs], "seeds": seeds,
                      "estimation": [r.get("estimation") for r in runs],
                      "lease_lapsed_runs": sum(done[(m, src, sd)].get("lapsed_attempts", 0)
                                               for src, sd in [("ground_truth", None)] + [("sensors", x) for x in seeds]),
                      "quantities": {q: judge(truth, runs, q) for q in QUANTITIES}}
        checked_ok = all(x["ok"] is not False for q in MISSIONS[m][2] for x in results[m]["quantities"][q]["seeds"])
        results[m]["checked_pass"] = checked_ok and not truth.get("fell") and not any(results[m]["sensors_fell"])
    md = table(results, seeds)
    print(md)
    with open(os.path.join(a.out, "tracking.json"), "w") as f:
        json.dump({"ratio": RATIO, "floors": {q: v[2] for q, v in QUANTITIES.items()}, "missions": results},
                  f, indent=1)
    with open(os.path.join(a.out, "tracking.md"), "w") as f:
        f.write(md + "\n")
    failing = [m for m, r in results.items() if not r["checked_pass"]]
    print(f"checked quantities over the bound (or a fall): {', '.join(failing) or 'none'}")
    print(f"written {os.path.join(a.out, 'tracking.json')}, {os.path.join(a.out, 'tracking.md')}")
    for j in errors:
        print(f"ERROR {j['mission']} {j['source']} {j['seed']}: {j['error']}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
