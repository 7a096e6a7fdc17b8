#!/usr/bin/env python3
"""Batched calls against a Python loop of single calls, on the same inputs.

  PYTHONPATH=build-py/python /usr/bin/python3 python/bench_batch.py [--pairs N] [--configs M] [--repeats R]

Times (time.perf_counter, best of R):
  - signed_distance_batch on N capsule-box and N sphere-sphere rows, against a
    loop of signed_distance over the same pairs (shapes built before the loop);
  - Monitor.class_minimums_batch on M configurations of the mobile manipulator
    among obstacles, against a loop of update + closest_by_class.
Prints microseconds per pair (or per configuration) and the ratio, and checks
that both ways give the same numbers.
"""

import argparse
import math
import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
# The source folder python/clearance (no compiled module) must not shadow the built package.
sys.path = [p for p in sys.path if pathlib.Path(p or ".").resolve() != HERE]
import clearance  # noqa: E402

PROJECT_DIR = HERE.parent


def best_of(repeats, function):
    best = math.inf
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
         2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
         2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1)


def capsule_rows(rng, n):
    centre = rng.uniform(-1, 1, (n, 3))
    half = rng.normal(size=(n, 3))
    half *= rng.uniform(0.05, 0.5, (n, 1)) / np.linalg.norm(half, axis=1, keepdims=True)
    return np.column_stack([centre - half, centre + half, rng.uniform(0.02, 0.3, n)])


def box_rows(rng, n):
    return np.column_stack([rng.uniform(-1, 1, (n, 3)), random_rotations(rng, n), rng.uniform(0.05, 0.5, (n, 3))])


def sphere_rows(rng, n):
    return np.column_stack([rng.uniform(-1, 1, (n, 3)), rng.uniform(0.05, 0.5, n)])


def make_shape(kind, row):
    if kind == "sphere":
        return clearance.Sphere(row[:3], row[3])
    if kind == "capsule":
        return clearance.Capsule(row[:3], row[3:6], row[6])
    return clearance.Box((row[3:12].reshape(3, 3), row[:3]), row[12:15])


def bench_kernels(kind_a, A, kind_b, B, repeats):
    n = len(A)
    shapes = [(make_shape(kind_a, a), make_shape(kind_b, b)) for a, b in zip(A, B)]
    sd = clearance.signed_distance
    t_loop, loop = best_of(repeats, lambda: [sd(a, b).distance for a, b in shapes])
    t_batch, batch = best_of(repeats, lambda: clearance.signed_distance_batch(kind_a, A, kind_b, B))
    assert np.array_equal(np.array(loop), batch["distance"]), "batch and loop disagree"
    print(f"{kind_a}-{kind_b:8s} N={n:7d}: loop {1e6 * t_loop / n:8.3f} us/pair, "
          f"batch {1e6 * t_batch / n:8.3f} us/pair, ratio {t_loop / t_batch:6.1f}x")


def bench_monitor(configs, repeats):
    model = clearance.load_urdf(str(PROJECT_DIR / "robots" / "mobile_manipulator.urdf"))
    monitor = clearance.Monitor(model)
    rng = np.random.default_rng(1)
    monitor.add_obstacle(clearance.Halfspace([0, 0, 1], -0.01))
    for _ in range(8):
        monitor.add_obstacle(clearance.Sphere(rng.uniform([-1.5, -1.5, 0.2], [1.5, 1.5, 1.5]), 0.1))
    lower = np.where(np.isfinite(model.lower_limits), model.lower_limits, -math.pi)
    upper = np.where(np.isfinite(model.upper_limits), model.upper_limits, math.pi)
    Q = rng.uniform(lower, upper, (configs, model.num_positions))
    bases = np.column_stack([rng.uniform(-0.2, 0.2, configs), rng.uniform(-0.2, 0.2, configs),
                             rng.uniform(-math.pi, math.pi, configs)])
    classes = clearance.PAIR_CLASSES

    def loop():
        out = np.empty((configs, 5))
        for i in range(configs):
            monitor.update(Q[i], base=bases[i])
            by_class = monitor.closest_by_class()
            out[i] = [by_class[c].distance for c in classes]
        return out

    t_loop, looped = best_of(repeats, loop)
    t_batch, batch = best_of(repeats, lambda: monitor.class_minimums_batch(Q, bases))
    assert np.array_equal(looped, batch), "batch and loop disagree"
    print(f"class minima          M={configs:7d}: loop {1e6 * t_loop / configs:8.3f} us/config, "
          f"batch {1e6 * t_batch / configs:8.3f} us/config, ratio {t_loop / t_batch:6.1f}x "
          f"({monitor.num_obstacles} obstacles, {monitor.num_robot_pairs} robot pairs)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=100_000)
    parser.add_argument("--configs", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    bench_kernels("capsule", capsule_rows(rng, args.pairs), "box", box_rows(rng, args.pairs), args.repeats)
    bench_kernels("sphere", sphere_rows(rng, args.pairs), "sphere", sphere_rows(rng, args.pairs), args.repeats)
    bench_monitor(args.configs, args.repeats)


if __name__ == "__main__":
    main()
