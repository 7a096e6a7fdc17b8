#!/usr/bin/python3
"""Bar charts of `clearance bench`'s summary JSON.

usage: plot_bench.py SUMMARY.json TIMES.png [SPEEDUP.png]
       plot_bench.py --latency HISTOGRAM.json LATENCY.png

TIMES.png: ns per query (log scale), grouped by pair/state, one bar per
engine. SPEEDUP.png: clearance's speed-up over each FCL/libccd engine, with
the issue's goal ratios marked. LATENCY.png: the histograms monitor_bench
writes with --latency_histogram (the monitor loop's cycle times and the null
loop's), log-spaced bins, with p50, p99, p99.9 and max marked. Run with a
Python that has matplotlib
(/usr/bin/python3 on Debian).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

ENGINE_ORDER = [
    "clearance", "clearance_variant", "fcl_libccd", "fcl_indep", "fcl_collide", "ccd", "ccd_mpr", "bullet", "bullet_gjk"
]


def colour(engine):
    """The same colour for an engine in every chart."""
    k = ENGINE_ORDER.index(engine) if engine in ENGINE_ORDER else len(ENGINE_ORDER) + hash(engine) % 3
    return plt.get_cmap("tab10")(k % 10)


def ordered_engines(cases):
    present = {e for c in cases for e in c["engines"]}
    return [e for e in ENGINE_ORDER if e in present] + sorted(present - set(ENGINE_ORDER))


def grouped_bars(ax, cases, engines, value):
    """One group per case, one bar per engine; returns nothing, draws on ax."""
    width = 0.8 / max(len(engines), 1)
    for k, engine in enumerate(engines):
        xs, ys = [], []
        for i, c in enumerate(cases):
            v = value(c, engine)
            if v is not None and v > 0:
                xs.append(i - 0.4 + (k + 0.5) * width)
                ys.append(v)
        ax.bar(xs, ys, width, label=engine, color=colour(engine))
    ax.set_xticks(range(len(cases)))
    ax.set_xticklabels([f"{c['pair']}\n{c['state']}" for c in cases], rotation=60, ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.grid(axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)


def plot_times(summary, path):
    cases = summary["cases"]
    engines = ordered_engines(cases)

    def ns(c, e):
        r = c["engines"].get(e)
        return r["ns_per_query"] if r else None

    fig, ax = plt.subplots(figsize=(max(8, 0.9 * len(cases) + 2), 6))
    grouped_bars(ax, cases, engines, ns)
    ax.set_ylabel("time per query (ns, log scale)")
    ax.set_title("clearance kernels vs FCL 0.7, libccd and Bullet 3.24 (median CPU time, same pose pool per group)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_speedups(summary, path):
    cases = summary["cases"]
    engines = [e for e in ordered_engines(cases) if e not in ("clearance", "clearance_variant")]

    def ratio(c, e):
        return c.get("speedup_over", {}).get(e)

    fig, ax = plt.subplots(figsize=(max(8, 0.9 * len(cases) + 2), 6))
    grouped_bars(ax, cases, engines, ratio)
    index = {(c["pair"], c["state"]): i for i, c in enumerate(cases)}
    for g in summary.get("goals", []):
        i = index.get((g["pair"], g["state"]))
        if i is None:
            continue
        colour = "green" if g.get("met") else "red"
        ax.hlines(g["goal_ratio"], i - 0.45, i + 0.45, colors=colour, linestyles="--", linewidth=1)
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.set_ylabel("speed-up of clearance (x, log scale); dashes: goals (green met, red not)")
    ax.set_title("clearance speed-up over each engine")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_latency(histogram, path):
    """Cycle-time histograms of the MonitorLatency rows, one line per loop."""
    per_decade = histogram["bins_per_decade"]
    low = histogram["low_ns"]
    fig, ax = plt.subplots(figsize=(10, 6))
    styles = {"p50_ns": ":", "p99_ns": "-.", "p999_ns": "--", "max_ns": "-"}
    for k, (name, row) in enumerate(sorted(histogram["rows"].items())):
        counts = row["counts"]
        edges = [low * 10 ** (i / per_decade) / 1e3 for i in range(len(counts) + 1)]  # us
        c = plt.get_cmap("tab10")(k % 10)
        ax.stairs(counts, edges, label=name, color=c, linewidth=1.5)
        for key, style in styles.items():
            if row.get(key):
                ax.axvline(row[key] / 1e3, color=c, linestyle=style, linewidth=0.8, alpha=0.8)
    used = [i for row in histogram["rows"].values() for i, n in enumerate(row["counts"]) if n > 0]
    if used:
        ax.set_xlim(low * 10 ** ((min(used) - 2) / per_decade) / 1e3, low * 10 ** ((max(used) + 3) / per_decade) / 1e3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cycle time (us, log scale); vertical lines: p50 (dotted), p99 (dash-dot), p99.9 (dashed), max")
    ax.set_ylabel("cycles per bin (log scale)")
    ax.set_title("monitor loop latency vs a pure-arithmetic loop of the same median")
    ax.grid(which="both", alpha=0.3)
    ax.legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_perception(summary, path):
    """Loop time against obstacle-set size, log-log: point clouds and OctoMaps, ours and FCL's."""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for kind, marker in (("PointCloud", "o"), ("Octomap", "s")):
        rows = summary["perception"].get(kind, [])
        for engine in ("clearance", "fcl"):
            pts = [(r["size"], r[engine + "_us"]) for r in rows if r.get(engine + "_us")]
            if pts:
                xs, ys = zip(*pts)
                ax.plot(xs, ys, marker=marker, color=colour(engine),
                        linestyle="-" if kind == "PointCloud" else "--",
                        label="%s, %s" % (engine, "points" if kind == "PointCloud" else "OctoMap leaves"))
    ax.axhline(20.0, color="k", linewidth=0.8, linestyle=":", label="goal at 10^5 points: 20 us")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("points (or occupied leaves) in the obstacle set")
    ax.set_ylabel("loop time (us, median CPU): update + every class minimum")
    ax.set_title("dual-arm mobile manipulator against perceived obstacles")
    ax.grid(which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) == 4 and argv[1] == "--perception":
        with open(argv[2]) as f:
            summary = json.load(f)
        if not summary.get("perception"):
            sys.stderr.write("plot_bench.py: no perception rows in %s\n" % argv[2])
            return 1
        plot_perception(summary, argv[3])
        return 0
    if len(argv) == 4 and argv[1] == "--latency":
        with open(argv[2]) as f:
            histogram = json.load(f)
        if not histogram.get("rows"):
            sys.stderr.write("plot_bench.py: no latency rows in %s\n" % argv[2])
            return 1
        plot_latency(histogram, argv[3])
        return 0
    if len(argv) not in (3, 4):
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        summary = json.load(f)
    if not summary.get("cases"):
        sys.stderr.write("plot_bench.py: no cases in %s\n" % argv[1])
        return 1
    plot_times(summary, argv[2])
    if len(argv) == 4:
        plot_speedups(summary, argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
