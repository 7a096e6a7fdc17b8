#!/usr/bin/python3
"""Loop time against obstacle count (log-log) from `clearance bench`'s summary JSON.

usage: plot_monitor.py SUMMARY.json LOOP.png

Reads summary["monitor"]["loop"]: one entry per obstacle count with
clearance_us and fcl_us. Run with a Python that has matplotlib
(/usr/bin/python3 on Debian).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402


def main(summary_path, png_path):
    with open(summary_path) as f:
        loop = json.load(f)["monitor"]["loop"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for engine, label, marker in (("clearance", "clearance", "o"), ("fcl", "FCL mirror", "s")):
        points = [(e["obstacles"], e[engine + "_us"]) for e in loop if e.get(engine + "_us") is not None]
        if points:
            xs, ys = zip(*points)
            ax.plot(xs, ys, marker=marker, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("obstacles")
    ax.set_ylabel("loop time (µs, median CPU)")
    ax.set_title("Mobile manipulator: update + all pair classes")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
