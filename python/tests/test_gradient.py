"""monitor.distance_gradient(pair) against central finite differences of the
monitor's own class minimum, on random configurations of the mobile
manipulator among random spheres (a sphere's closest point to a link's
capsule or box is unique unless touching or equidistant from two box faces:
pairs within TIE_GAP of another pair of their class or of touching are
skipped)."""

import math

import numpy as np
import pytest

import clearance
from conftest import DEFAULT_ROBOT
from test_robot import random_configuration

# rad or m. The central difference's error is h^2 d'''/6 (~1e-13 here) plus
# the rounding of ~1 m poses over 2h (~1e-9 m/rad).
STEP = 1e-6
RELATIVE = 1e-6  # of the gradient's largest entry
ROUNDING_FLOOR = 2e-9  # m/rad
TIE_GAP = 1e-4  # m: a step moves no robot point by more than a few micrometres
TOUCHING = 1e-5  # m


@pytest.fixture(scope="module")
def scene():
    model = clearance.load_urdf(str(DEFAULT_ROBOT))
    monitor = clearance.Monitor(model)
    rng = np.random.default_rng(21)
    for _ in range(40):
        centre = np.array([0.3, 0.0, 0.8]) + rng.uniform(-1.0, 1.0, size=3)
        monitor.add_obstacle(clearance.Sphere(centre, rng.uniform(0.02, 0.15)))
    return monitor


def same_pair(x, y):
    return repr(x.a) == repr(y.a) and repr(x.b) == repr(y.b)


def class_distance(monitor, q, base, expected):
    monitor.update(q, base)
    p = monitor.closest(expected.pair_class)
    return p.distance if same_pair(p, expected) else math.nan


def unique(monitor, pair):
    if abs(pair.distance) < TOUCHING:
        return False
    near = [p for p in monitor.pairs_within(pair.distance + TIE_GAP) if p.pair_class == pair.pair_class]
    return len(near) == 1


def test_gradient_matches_central_differences(scene):
    monitor = scene
    model = monitor.model
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(12):
        q = random_configuration(model, rng)
        base = (rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-3.0, 3.0))
        for pair_class in ("arm_obstacle", "base_obstacle"):
            monitor.update(q, base)
            pair = monitor.closest(pair_class)
            if not pair.found or not unique(monitor, pair):
                continue
            d_dq, d_dbase = monitor.distance_gradient(pair)
            assert d_dq.shape == (model.num_positions,)
            assert d_dbase.shape == (3,)
            fd_q = np.empty(model.num_positions)
            for i in range(model.num_positions):
                plus, minus = q.copy(), q.copy()
                plus[i] += STEP
                minus[i] -= STEP
                fd_q[i] = (class_distance(monitor, plus, base, pair) - class_distance(monitor, minus, base, pair)) / (
                    2 * STEP
                )
            fd_base = np.empty(3)
            for k in range(3):
                plus, minus = list(base), list(base)
                plus[k] += STEP
                minus[k] -= STEP
                fd_base[k] = (
                    class_distance(monitor, q, tuple(plus), pair) - class_distance(monitor, q, tuple(minus), pair)
                ) / (2 * STEP)
            assert np.all(np.isfinite(fd_q)) and np.all(np.isfinite(fd_base)), "another pair became the minimum"
            for analytic, fd in ((d_dq, fd_q), (d_dbase, fd_base)):
                tol = max(RELATIVE * np.max(np.abs(fd)), ROUNDING_FLOOR)
                np.testing.assert_allclose(analytic, fd, rtol=0, atol=tol)
            checked += 1
    assert checked >= 12


def test_robot_pair_does_not_depend_on_the_base(scene):
    monitor = scene
    rng = np.random.default_rng(6)
    monitor.update(random_configuration(monitor.model, rng), (0.5, -0.3, 2.0))
    pair = monitor.closest("arm_arm")
    _, d_dbase = monitor.distance_gradient(pair)
    np.testing.assert_allclose(d_dbase, 0.0, atol=1e-12)


def test_no_pair_raises_naming_the_pair():
    monitor = clearance.Monitor(clearance.load_urdf(str(DEFAULT_ROBOT)))
    pair = monitor.closest("arm_obstacle")  # no obstacles: not found
    assert not pair.found
    with pytest.raises(ValueError, match="pair"):
        monitor.distance_gradient(pair)
