#!/usr/bin/env python3
"""Horizon sweep report: Google Benchmark JSON of bench/mpc/horizon_sweep_bench.cc ->
out/bench/mpc_horizon.json (records), out/bench/mpc_horizon.png (solve time against
horizon) and a plain-text table on stdout.

    bench/mpc/plot_horizon.py RAW.json [--json-out FILE] [--png FILE] [--no-plot]

Reads the benchmarks named HorizonSweep/gait:G/formulation:F/solver:S/T:SECONDS/...
(other benchmarks in the file are ignored). Per sweep point it takes the "median"
aggregate over the repetitions (or, when the file holds single runs, the median of the
runs) of the per-run counters build_us_p50, solve_us_p50, solve_us_p90, solver_iterations,
n_vars, n_constraints, N. Each record has exactly the fields of RECORD_FIELDS:
build_ms_median / solve_ms_median / solve_ms_p90 are those medians in ms, iterations the
mean solver iterations per solve. Python 3 standard library; matplotlib (Debian's
python3-matplotlib) only for the PNG. Exit status 1 when a sweep point reported an error
(the records and plot of the others are still written) or when there is no sweep point.
"""

import argparse
import json
import os
import statistics
import sys

RECORD_FIELDS = (
    "formulation", "solver", "gait", "horizon_s", "N", "n_vars", "n_constraints",
    "build_ms_median", "solve_ms_median", "solve_ms_p90", "iterations",
)
FORMULATIONS = ("sparse_all_legs", "sparse_stance", "condensed")
PREFIX = "HorizonSweep"
BUDGET_MS = 1000.0 / 30.0   # a 30 Hz MPC
TARGET_MS = 1.0             # the project's aim
FORCE_DIFF_NOTE_N = 0.5     # flag a pair whose forces are this far off the reference

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def parse_name(run_name):
    """{'gait': .., 'formulation': .., 'solver': .., 'T': ..} of a sweep name, or None."""
    parts = run_name.split("/")
    if not parts or parts[0] != PREFIX:
        return None
    keys = {}
    for part in parts[1:]:
        if ":" in part:
            key, value = part.split(":", 1)
            keys[key] = value
    if not all(k in keys for k in ("gait", "formulation", "solver", "T")):
        return None
    return keys


def _median_counters(entries):
    """Median over single runs of every numeric field."""
    out = {}
    for key in entries[0]:
        values = [e[key] for e in entries if isinstance(e.get(key), (int, float))]
        if len(values) == len(entries) and not isinstance(entries[0][key], bool):
            out[key] = statistics.median(values)
    return out


def load(raw):
    """(records, errors, extras) from a Google Benchmark JSON document (a dict).

    records: list of dicts with exactly RECORD_FIELDS, sorted by gait, pair, horizon.
    errors: list of (run_name, message) of sweep points that reported an error.
    extras: per (gait, formulation, solver, horizon_s), for the table: 'solve_ms_stddev'
    (spread of the per-run medians), 'failures' and 'ticks' (totals), 'cpu_share' (thread
    CPU / wall time of a tick; < 1 when the machine's load stretched the wall times, None
    if not measured), 'tick_cpu_ms' (median thread CPU time of a whole tick, or None), 'force_diff_N' (largest force difference from a reference solver,
    None if not checked).
    """
    groups = {}
    errors = []
    for b in raw.get("benchmarks", []):
        run_name = b.get("run_name", b.get("name", ""))
        keys = parse_name(run_name)
        if keys is None:
            continue
        if b.get("error_occurred"):  # once per repetition in the file: keep one
            error = (run_name, b.get("error_message", "error"))
            if error not in errors:
                errors.append(error)
            continue
        g = groups.setdefault(run_name, {"keys": keys, "median": None, "stddev": None,
                                         "mean": None, "runs": []})
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") in ("median", "stddev", "mean"):
                g[b["aggregate_name"]] = b
        else:
            g["runs"].append(b)

    records, extras = [], {}
    for run_name, g in groups.items():
        keys = g["keys"]
        if keys["formulation"] not in FORMULATIONS:
            raise ValueError("%s: unknown formulation %r" % (run_name, keys["formulation"]))
        if g["median"] is not None:
            m = g["median"]
        elif g["runs"]:
            m = _median_counters(g["runs"])
        else:
            continue
        try:
            record = {
                "formulation": keys["formulation"],
                "solver": keys["solver"],
                "gait": keys["gait"],
                "horizon_s": float(keys["T"]),
                "N": int(round(m["N"])),
                "n_vars": int(round(m["n_vars"])),
                "n_constraints": int(round(m["n_constraints"])),
                "build_ms_median": m["build_us_p50"] / 1000.0,
                "solve_ms_median": m["solve_us_p50"] / 1000.0,
                "solve_ms_p90": m["solve_us_p90"] / 1000.0,
                "iterations": float(m["solver_iterations"]),
            }
        except KeyError as e:
            raise ValueError("%s: counter %s missing" % (run_name, e)) from None
        records.append(record)
        if g["stddev"] is not None:
            stddev = g["stddev"].get("solve_us_p50", 0.0) / 1000.0
        elif len(g["runs"]) > 1:
            stddev = statistics.stdev(r["solve_us_p50"] for r in g["runs"]) / 1000.0
        else:
            stddev = 0.0
        # Failures: the mean over repetitions times their count is the total.
        if g["mean"] is not None:
            failures = g["mean"].get("failures", 0.0) * g["mean"].get("repetitions", 1)
            ticks = g["mean"].get("ticks", 0.0) * g["mean"].get("repetitions", 1)
        else:
            failures = sum(r.get("failures", 0.0) for r in g["runs"]) if g["runs"] else m.get("failures", 0.0)
            ticks = sum(r.get("ticks", 0.0) for r in g["runs"]) if g["runs"] else m.get("ticks", 0.0)
        wall, cpu = m.get("tick_wall_us_p50"), m.get("tick_cpu_us_p50")
        extras[(record["gait"], record["formulation"], record["solver"], record["horizon_s"])] = {
            "solve_ms_stddev": stddev, "failures": int(round(failures)), "ticks": int(round(ticks)),
            "cpu_share": cpu / wall if wall and cpu is not None else None,
            "tick_cpu_ms": cpu / 1000.0 if cpu is not None else None,
            "force_diff_N": m.get("force_diff_N")}

    order = {f: i for i, f in enumerate(FORMULATIONS)}
    records.sort(key=lambda r: (r["gait"] != "trot", r["gait"], order[r["formulation"]],
                                r["solver"], r["horizon_s"]))
    return records, errors, extras


def pair_name(r):
    return "%s+%s" % (r["formulation"], r["solver"])


def find(records, gait, formulation, solver, horizon_s):
    for r in records:
        if (r["gait"], r["formulation"], r["solver"]) == (gait, formulation, solver) and \
                abs(r["horizon_s"] - horizon_s) < 1e-9:
            return r
    return None


def ratios_at(records, gait, horizon_s=1.0):
    """{label: sparse_all_legs / condensed solve-median ratio} at horizon_s."""
    out = {}
    all_legs = find(records, gait, "sparse_all_legs", "admm", horizon_s)
    for solver in ("dual_active_set", "admm"):
        condensed = find(records, gait, "condensed", solver, horizon_s)
        if all_legs and condensed and condensed["solve_ms_median"] > 0:
            out["sparse_all_legs+admm / condensed+" + solver] = \
                all_legs["solve_ms_median"] / condensed["solve_ms_median"]
    return out


def fastest_per_horizon(records, gait):
    """[(horizon_s, record)] with the smallest solve median at each horizon."""
    best = {}
    for r in records:
        if r["gait"] != gait:
            continue
        h = r["horizon_s"]
        if h not in best or r["solve_ms_median"] < best[h]["solve_ms_median"]:
            best[h] = r
    return sorted(best.items())


def table(records, errors, extras):
    """The plain-text report."""
    lines = []
    gaits = []
    for r in records:
        if r["gait"] not in gaits:
            gaits.append(r["gait"])
    for gait in gaits:
        rows = [r for r in records if r["gait"] == gait]
        pairs = []
        for r in rows:
            if pair_name(r) not in pairs:
                pairs.append(pair_name(r))
        horizons = sorted({r["horizon_s"] for r in rows})
        lines.append("gait %s, per formulation+solver: build and solve median, solve p90 and "
                     "spread (stddev of the run medians), ms; mean solver iterations; cpu%% = "
                     "thread CPU / wall time of a tick (below 100: the load stretched it); tick_cpu = "
                     "median thread CPU time of a whole tick (build + solve + checks), ms, less "
                     "sensitive to load; ticks = timed MPC ticks over all repetitions" % gait)
        for pair in pairs:
            lines.append("  %s" % pair)
            lines.append("    %5s %3s %7s %7s %9s %9s %9s %9s %8s %5s %9s %6s" % (
                "T s", "N", "n_vars", "n_cons", "build", "solve", "p90", "spread", "iters",
                "cpu%", "tick_cpu", "ticks"))
            for h in horizons:
                r = next((x for x in rows if pair_name(x) == pair and x["horizon_s"] == h), None)
                if r is None:
                    lines.append("    %5.2f  (missing)" % h)
                    continue
                e = extras.get((gait, r["formulation"], r["solver"], h), {})
                note = ""
                if e.get("failures"):
                    note += "  %d of %d ticks FAILED" % (e["failures"], e.get("ticks", 0))
                if e.get("force_diff_N") is not None and e["force_diff_N"] > FORCE_DIFF_NOTE_N:
                    note += "  forces off the reference by up to %.2f N" % e["force_diff_N"]
                share = e.get("cpu_share")
                tick_cpu = e.get("tick_cpu_ms")
                lines.append("    %5.2f %3d %7d %7d %9.3f %9.3f %9.3f %9.3f %8.1f %5s %9s %6d%s" % (
                    h, r["N"], r["n_vars"], r["n_constraints"], r["build_ms_median"],
                    r["solve_ms_median"], r["solve_ms_p90"], e.get("solve_ms_stddev", 0.0),
                    r["iterations"], "%.0f" % (100 * share) if share is not None else "-",
                    "%.3f" % tick_cpu if tick_cpu is not None else "-", e.get("ticks", 0), note))
        lines.append("  compact (solve median / p90 ms):")
        lines.append("    %-5s" % "T s" + "".join(" %27s" % p for p in pairs))
        for h in horizons:
            cells = []
            for pair in pairs:
                r = next((x for x in rows if pair_name(x) == pair and x["horizon_s"] == h), None)
                cells.append(" %27s" % ("%.3f / %.3f" % (r["solve_ms_median"], r["solve_ms_p90"])
                                        if r else "-"))
            lines.append("    %-5.2f" % h + "".join(cells))
        for label, ratio in ratios_at(records, gait).items():
            lines.append("  ratio at T = 1.0 s, %s: %.1fx" % (label, ratio))
        lines.append("  fastest pair per horizon (solve median):")
        for h, r in fastest_per_horizon(records, gait):
            lines.append("    T %.2f s (N %d): %s  %.3f ms (p90 %.3f, build %.3f)" % (
                h, r["N"], pair_name(r), r["solve_ms_median"], r["solve_ms_p90"],
                r["build_ms_median"]))
        t12 = [r for r in rows if abs(r["horizon_s"] - 1.2) < 1e-9]
        if t12:
            lines.append("  T = 1.2 s: build + solve median (p90 of solve) against 1 ms and "
                         "33 ms (30 Hz):")
            for r in t12:
                total = r["build_ms_median"] + r["solve_ms_median"]
                total90 = r["build_ms_median"] + r["solve_ms_p90"]
                lines.append("    %-32s %9.3f ms (%9.3f)  < 1 ms: %-3s  < 33 ms: %s" % (
                    pair_name(r), total, total90,
                    "yes" if total90 < TARGET_MS else ("median" if total < TARGET_MS else "no"),
                    "yes" if total90 < BUDGET_MS else ("median" if total < BUDGET_MS else "no")))
        lines.append("")
    for run_name, message in errors:
        lines.append("ERROR %s: %s" % (run_name, message))
    return "\n".join(lines)


def plot(records, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    gaits = [g for g in ("trot", "stand") if any(r["gait"] == g for r in records)]
    gaits += sorted({r["gait"] for r in records} - set(gaits))
    fig, axes = plt.subplots(1, len(gaits), figsize=(6.5 * len(gaits), 5), sharey=True,
                             squeeze=False)
    for ax, gait in zip(axes[0], gaits):
        rows = [r for r in records if r["gait"] == gait]
        pairs = []
        for r in rows:
            if pair_name(r) not in pairs:
                pairs.append(pair_name(r))
        for pair in pairs:
            pts = sorted((r for r in rows if pair_name(r) == pair), key=lambda r: r["horizon_s"])
            x = [r["horizon_s"] for r in pts]
            line, = ax.plot(x, [r["solve_ms_median"] for r in pts], marker="o", label=pair)
            ax.fill_between(x, [r["solve_ms_median"] for r in pts],
                            [r["solve_ms_p90"] for r in pts], color=line.get_color(), alpha=0.2)
        ax.axhline(BUDGET_MS, color="red", linestyle="--", linewidth=1)
        ax.text(0.01, BUDGET_MS * 1.1, "33 ms (30 Hz)", color="red", fontsize=8, ha="left",
                transform=ax.get_yaxis_transform())
        ax.axhline(TARGET_MS, color="gray", linestyle=":", linewidth=1)
        ax.text(0.01, TARGET_MS * 1.1, "1 ms", color="gray", fontsize=8, ha="left",
                transform=ax.get_yaxis_transform())
        ax.set_yscale("log")
        ax.set_xlabel("horizon T (s), dt = 0.03 s")
        ax.set_title("%s: QP solve time (median; band to p90)" % gait)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("solve time (ms)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("raw", help="Google Benchmark JSON (--benchmark_out)")
    parser.add_argument("--json-out", default=os.path.join(ROOT, "out", "bench", "mpc_horizon.json"))
    parser.add_argument("--png", default=os.path.join(ROOT, "out", "bench", "mpc_horizon.png"))
    parser.add_argument("--no-plot", action="store_true", help="skip the PNG")
    args = parser.parse_args(argv)

    with open(args.raw) as f:
        raw = json.load(f)
    records, errors, extras = load(raw)
    if not records:
        print("no HorizonSweep benchmarks in %s" % args.raw, file=sys.stderr)
        for run_name, message in errors:
            print("ERROR %s: %s" % (run_name, message), file=sys.stderr)
        return 1
    context = raw.get("context", {})
    load_avg = context.get("load_avg")
    print("horizon sweep: %s, %s CPUs, load average at start %s" % (
        context.get("date", "?"), context.get("num_cpus", "?"),
        ", ".join("%.2f" % v for v in load_avg) if load_avg else "?"))
    print(table(records, errors, extras))
    os.makedirs(os.path.dirname(os.path.abspath(args.json_out)), exist_ok=True)
    with open(args.json_out, "w") as f:
        json.dump(records, f, indent=1)
        f.write("\n")
    print("wrote %s (%d records)" % (args.json_out, len(records)))
    if not args.no_plot:
        os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
        plot(records, args.png)
        print("wrote %s" % args.png)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
