#!/usr/bin/env python3
"""State-estimation accuracy benchmark: 60 s trots at 0.5 and 1.0 m/s (lock-step), each run
on the estimate from SensorState (the default) and once on the sim's ground truth, the
estimate scored against the truth by the mission runner (summary `estimation`), and the
tracking errors of the two compared (ratio sensors / ground truth).

  /usr/bin/python3 bench/estimation/accuracy.py [--build build] [--out out/bench/estimation]
      [--seeds 1,2,3] [--variant NAME=CONFIG.yaml ...] [--missions bench_trot_60s_10]
      [--domain N]

--seeds: one sensors run per sim sensor seed (sensor_seed in a generated sim YAML); the
ground-truth run does not depend on it and runs once. --variant: service configs to compare
(A/B), run interleaved (seed 1: A, B; seed 2: A, B; ...) so a drift of the machine hits
both alike; default one variant, the shipped deploy/config/a1.yaml. Lock-step runs are
bit-identical for a seed, so the spread comes from the seeds.

Prints one table line per run, then per variant the mean, standard deviation and range
over the seeds, and writes OUT/accuracy.json. A measurement, not a test: it asserts
nothing (the targets, issue 16: velocity RMS <= 0.05 m/s, xy drift <= 1 % of the distance
walked, height RMS <= 1 cm; tracking within 25 % of the ground-truth run's).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MISSIONS = ("bench_trot_60s_05", "bench_trot_60s_10")
TRACKING = ("vx_rms_error", "vy_rms_error", "yaw_rate_rms_error", "height_rms_error")
ESTIMATION = ("velocity_rms_error", "xy_drift_per_m", "height_rms_error")
HEADER = (f"{'mission':18} {'variant':10} {'seed':>4} {'fell':5} {'v RMS':>7} {'drift':>7} "
          f"{'of m':>6} {'z RMS':>7} {'yaw':>7} {'td ms':>6} {'false':>5} | tracking vx, vy, yaw, z RMS")


def run(build, mission, source, out, config=None, sim_config=None, domain=None):
    """One demo run; returns its summary."""
    argv = [sys.executable, os.path.join(ROOT, "clients", "demo", "demo.py"), "--build", build,
            "--mission", os.path.join(ROOT, "missions", mission + ".yaml"), "--estimation", source,
            "--no-plots", "--out", out]
    if domain is not None:
        argv += ["--domain", str(domain)]
    if config:
        argv += ["--config", config]
    if sim_config:
        argv += ["--sim-config", sim_config]
    done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    summary = os.path.join(out, "summary.json")
    if not os.path.isfile(summary):
        sys.exit(f"{mission} ({source}): no summary (demo exit {done.returncode}):\n{done.stdout[-2000:]}")
    with open(summary) as f:
        return json.load(f)


def line(mission, variant, seed, s):
    e = s["estimation"]
    return (f"{mission:18} {variant:10} {seed:>4} {str(s['fell']):5} {e['velocity_rms_error']:7.4f} "
            f"{100 * e['xy_drift_per_m']:6.2f}% {e['distance_walked_m']:6.1f} "
            f"{e['height_rms_error']:7.4f} {e['yaw_drift_deg']:+7.2f} "
            f"{e['contact_delay_ms'] or 0:6.1f} {e['false_contacts']:5d} | "
            + ", ".join(f"{s.get(k) or 0:.4f}" for k in TRACKING))


def spread(values):
    """mean ± std [min, max] of a list."""
    m = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return {"mean": m, "std": sd, "min": min(values), "max": max(values), "n": len(values)}


def summarise(runs, truth):
    """Per variant: spread of the estimation figures and of the tracking ratios."""
    out = {}
    for key in ESTIMATION:
        out[key] = spread([r["estimation"][key] for r in runs])
    for key in TRACKING:
        if truth.get(key):
            out["ratio_" + key] = spread([r[key] / truth[key] for r in runs])
    return out


def write_seed_config(out, seed):
    path = os.path.join(out, f"sim-seed-{seed}.yaml")
    with open(path, "w") as f:
        f.write(f"sensor_seed: {seed}\n")
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "bench", "estimation"))
    p.add_argument("--seeds", default="1", help="comma-separated sensor seeds (default 1)")
    p.add_argument("--variant", action="append", default=[],
                   help="NAME=CONFIG: a service config to compare (repeatable)")
    p.add_argument("--missions", default=",".join(MISSIONS))
    p.add_argument("--domain", type=int, help="DDS domain of every run (default: the demo picks a free one)")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    seeds = [int(x) for x in a.seeds.split(",")]
    variants = [v.split("=", 1) for v in a.variant] or [["default", None]]
    results = {}
    print(HEADER, flush=True)
    for mission in a.missions.split(","):
        print(f"[bench] {mission} on ground_truth ...", file=sys.stderr, flush=True)
        truth = run(a.build, mission, "ground_truth", os.path.join(a.out, f"{mission}-ground_truth"),
                    domain=a.domain)
        print(line(mission, "truth", "-", truth), flush=True)
        r = results.setdefault(mission, {"ground_truth": {"fell": truth["fell"],
                                                          **{k: truth.get(k) for k in TRACKING}},
                                         "variants": {}})
        runs = {name: [] for name, _ in variants}
        for seed in seeds:
            sim_config = write_seed_config(a.out, seed)
            for name, config in variants:
                print(f"[bench] {mission} {name} seed {seed} ...", file=sys.stderr, flush=True)
                s = run(a.build, mission, "sensors", os.path.join(a.out, f"{mission}-{name}-{seed}"),
                        config, sim_config, a.domain)
                runs[name].append(s)
                print(line(mission, name, seed, s), flush=True)
        for name, _ in variants:
            stats = summarise(runs[name], r["ground_truth"])
            r["variants"][name] = {"runs": [{"seed": seed, "fell": s["fell"], "estimation": s["estimation"],
                                             **{k: s.get(k) for k in TRACKING}}
                                            for seed, s in zip(seeds, runs[name])],
                                   "summary": stats}
            print(f"  {mission} {name} over {len(seeds)} seed(s), mean ± std [min, max]:")
            for key, v in stats.items():
                print(f"    {key:28} {v['mean']:.4f} ± {v['std']:.4f} [{v['min']:.4f}, {v['max']:.4f}]")
    with open(os.path.join(a.out, "accuracy.json"), "w") as f:
        json.dump(results, f, indent=1)
    print(f"written {os.path.join(a.out, 'accuracy.json')}")


if __name__ == "__main__":
    main()
