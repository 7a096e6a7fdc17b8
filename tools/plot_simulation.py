#!/usr/bin/python3
"""Plots of one `clearance simulate` run.

usage: plot_simulation.py SUMMARY.json TRAJECTORY.csv OUT_DIR

Writes into OUT_DIR:
  path.png       the end-effector paths (and DMP targets) in 3-D with the
                 obstacles at t = 0 and the base's path on the floor;
  clearance.png  the minimum signed distance of every pair class over time;
  potential.png  the magnitude of each arm's obstacle term |p| and of the
                 whole-arm repulsion over time;
  velocity.png   the end effectors' Cartesian velocities and the base's
                 commands over time;
  cloud.png      with a sensor (cloud.csv beside the trajectory): the
                 perceived points of the kept scans from above, coloured by
                 time, over the obstacles' true outlines and the base path.
With a sensor, path.png also shows the points of the scans, and
clearance.png the clearance the controllers saw through the sensor.
Metres, seconds, world frame. Run with a Python that has matplotlib
(/usr/bin/python3 on Debian).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CLASSES = ["self", "arm_arm", "arm_base", "arm_obstacle", "base_obstacle"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for key in rows[0].keys():
        cols[key] = np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])
    return cols


def sphere_mesh(center, radius, n=16):
    u, v = np.mgrid[0:2 * math.pi:complex(0, n), 0:math.pi:complex(0, n // 2)]
    return (center[0] + radius * np.cos(u) * np.sin(v), center[1] + radius * np.sin(u) * np.sin(v),
            center[2] + radius * np.cos(v))


def draw_obstacle(ax, shape):
    kind = shape["type"]
    if kind == "sphere":
        ax.plot_surface(*sphere_mesh(shape["center"], shape["radius"]), color="tab:red", alpha=0.35, linewidth=0)
    elif kind == "capsule":
        p, q, r = np.array(shape["p"]), np.array(shape["q"]), shape["radius"]
        for t in np.linspace(0, 1, 12):
            ax.plot_surface(*sphere_mesh(p + t * (q - p), r, 10), color="tab:red", alpha=0.25, linewidth=0)
    elif kind == "box":
        c, R, h = np.array(shape["center"]), np.array(shape["rotation"]), np.array(shape["half_extents"])
        corners = [c + R @ (h * np.array(s)) for s in
                   [(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]]
        for i in range(8):
            for j in range(i + 1, 8):
                if bin(i ^ j).count("1") == 1:
                    ax.plot(*zip(corners[i], corners[j]), color="tab:red", linewidth=1)


def set_equal(ax, points):
    points = np.array(points)
    lo, hi = np.nanmin(points, axis=0), np.nanmax(points, axis=0)
    centre, half = (lo + hi) / 2, max(np.nanmax(hi - lo) / 2, 0.1)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def arms_in(cols):
    return [k[:-len("_ee_x")] for k in cols if k.endswith("_ee_x")]


def plot_path(summary, cols, out):
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    points = []
    for arm in arms_in(cols):
        ee = np.stack([cols[arm + "_ee_" + a] for a in "xyz"], axis=1)
        target = np.stack([cols[arm + "_target_" + a] for a in "xyz"], axis=1)
        ax.plot(*ee.T, label=arm + " end effector", linewidth=2)
        ax.plot(*target.T, linestyle="--", linewidth=1, label=arm + " DMP target")
        ax.scatter(*ee[0], marker="o", s=20)
        points += list(ee)
    for a in summary["arms"]:
        if not a["hold"] and a["goal_frame"] == "world":
            ax.scatter(*a["goal"], marker="*", s=120, color="k")
            points.append(a["goal"])
    if "base" in summary:
        ax.plot(cols["base_x"], cols["base_y"], np.zeros_like(cols["base_x"]), color="tab:gray", label="base")
        points += [[x, y, 0.0] for x, y in zip(cols["base_x"], cols["base_y"])]
    for o in summary["obstacles"]:
        if o["shape"]["type"] != "halfspace":
            draw_obstacle(ax, o["shape"])
    cloud = read_cloud(out)
    if cloud is not None:
        ax.scatter(cloud[:, 1], cloud[:, 2], cloud[:, 3], s=1, c="tab:purple", alpha=0.3, label="sensor points")
    for k in cols:
        if k.startswith("obstacle") and k.endswith("_x"):
            stem = k[:-2]
            ax.plot(cols[stem + "_x"], cols[stem + "_y"], cols[stem + "_z"], color="tab:red", linestyle=":")
    set_equal(ax, points)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    status = "collided" if summary["collided"] else "no collision"
    ax.set_title("%s: %s, min clearance %.3f m" % (summary["scenario"], status, summary["min_clearance_m"] or 0))
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "path.png"), dpi=110)
    plt.close(fig)


def read_cloud(out):
    """The kept sensor scans (t, x, y, z rows), or None without a sensor."""
    path = os.path.join(out, "cloud.csv")
    if not os.path.exists(path):
        return None
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data if data.size else None


def plot_cloud(summary, cols, cloud, out):
    fig, ax = plt.subplots(figsize=(7, 6))
    points = ax.scatter(cloud[:, 1], cloud[:, 2], c=cloud[:, 0], s=2, cmap="viridis", label="perceived points")
    fig.colorbar(points, ax=ax, label="scan time (s)")
    for o in summary["obstacles"]:
        shape = o["shape"]
        if shape["type"] == "sphere":
            ax.add_patch(plt.Circle(shape["center"][:2], shape["radius"], fill=False, color="tab:red"))
        elif shape["type"] == "box":
            c, R, h = np.array(shape["center"]), np.array(shape["rotation"]), np.array(shape["half_extents"])
            # The box's outline from above: its corners' convex hull in x-y.
            corners = np.array([c + R @ (h * np.array([sx, sy, sz]))
                                for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])[:, :2]
            centre = corners.mean(axis=0)
            order = np.argsort(np.arctan2(corners[:, 1] - centre[1], corners[:, 0] - centre[0]))
            ax.add_patch(plt.Polygon(corners[order], fill=False, color="tab:red"))
    if "base" in summary:
        ax.plot(cols["base_x"], cols["base_y"], color="tab:gray", label="base path")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: %d sensor scans, points of %d kept scans" % (
        summary["scenario"], summary["sensor"]["frames"], len(np.unique(cloud[:, 0]))))
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cloud.png"), dpi=110)
    plt.close(fig)


def plot_clearance(summary, cols, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    for c in CLASSES:
        y = cols["clearance_" + c]
        if np.isfinite(y).any():
            ax.plot(cols["t"], y, label=c)
    if "perceived_clearance_min" in cols:
        ax.plot(cols["t"], cols["perceived_clearance_min"], color="k", linestyle=":",
                label="robot-obstacle, as the sensor showed it")
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("minimum signed distance (m)")
    ax.set_title("Clearance per pair class")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "clearance.png"), dpi=110)
    plt.close(fig)


def plot_potential(summary, cols, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    for arm in arms_in(cols):
        ax.plot(cols["t"], cols[arm + "_potential"], label=arm + ": |p| obstacle term (DMP units)")
        ax.plot(cols["t"], cols[arm + "_repulsion"], linestyle="--", label=arm + ": strongest whole-arm push (m/s)")
    ax.set_xlabel("t (s)")
    ax.set_title("Potential field during the motion")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "potential.png"), dpi=110)
    plt.close(fig)


def plot_velocity(summary, cols, out):
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for arm in arms_in(cols):
        for a in "xyz":
            ax.plot(cols["t"], cols[arm + "_ee_v" + a], label="%s v%s" % (arm, a))
    ax.set_ylabel("end effector (m/s)")
    ax.legend(fontsize=7, ncol=3)
    ax.grid(alpha=0.3)
    bx.plot(cols["t"], cols["base_v"], label="base v (m/s)")
    bx.plot(cols["t"], cols["base_omega"], label="base ω (rad/s)")
    bx.set_xlabel("t (s)")
    bx.legend(fontsize=8)
    bx.grid(alpha=0.3)
    ax.set_title("Cartesian velocities")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "velocity.png"), dpi=110)
    plt.close(fig)


def main(summary_path, csv_path, out):
    with open(summary_path) as f:
        summary = json.load(f)
    cols = read_csv(csv_path)
    plot_path(summary, cols, out)
    plot_clearance(summary, cols, out)
    plot_potential(summary, cols, out)
    plot_velocity(summary, cols, out)
    cloud = read_cloud(out)
    if cloud is not None:
        plot_cloud(summary, cols, cloud, out)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
