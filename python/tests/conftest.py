"""Shared fixtures for the clearance Python tests.

The package is found through PYTHONPATH=<build>/python (CTest sets it); the
robot descriptions through CLEARANCE_PROJECT_DIR, or else the source tree
this file lives in.
"""

import os
import pathlib

import numpy as np
import pytest

import clearance

PROJECT_DIR = pathlib.Path(os.environ.get("CLEARANCE_PROJECT_DIR", pathlib.Path(__file__).resolve().parents[2]))
ROBOTS_DIR = PROJECT_DIR / "robots"
MOBILE_MANIPULATOR = ROBOTS_DIR / "dual_arm_box.urdf"
DEFAULT_ROBOT = ROBOTS_DIR / "mobile_manipulator.urdf"
SCENARIOS_DIR = ROBOTS_DIR / "scenarios"


@pytest.fixture(scope="session")
def mobile_manipulator():
    return clearance.load_urdf(str(MOBILE_MANIPULATOR))


def random_rotation(rng):
    """Uniform random rotation matrix (normalised Gaussian quaternion)."""
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def random_shape(rng, kind, spread=1.0):
    """A random shape of `kind` with sizes 0.05-1 m within `spread` m of the origin."""
    centre = rng.uniform(-spread, spread, size=3)
    if kind == "sphere":
        return clearance.Sphere(centre, rng.uniform(0.05, 1.0))
    if kind == "capsule":
        half = rng.normal(size=3)
        half *= rng.uniform(0.05, 1.0) / np.linalg.norm(half)
        return clearance.Capsule(centre - half, centre + half, rng.uniform(0.05, 0.5))
    if kind == "box":
        return clearance.Box((random_rotation(rng), centre), rng.uniform(0.05, 1.0, size=3))
    if kind == "halfspace":
        normal = rng.normal(size=3)
        return clearance.Halfspace(normal, rng.uniform(-spread, spread))
    raise ValueError(kind)


KINDS = ("sphere", "capsule", "box", "halfspace")
SUPPORTED_PAIRS = [(a, b) for a in KINDS for b in KINDS if not (a == "halfspace" and b == "halfspace")]
