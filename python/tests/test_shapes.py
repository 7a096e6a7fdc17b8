"""Shapes from Python and hand-derived signed distances (named configurations,
each also replayed under random rigid motions)."""

import math
import zlib

import numpy as np
import pytest

import clearance
from conftest import random_rotation

TIGHT = 1e-12  # m: closed-form answers on unit-sized inputs, a few ulps


# --- Construction and validation -------------------------------------------------------------

def test_attributes_are_numpy_arrays():
    s = clearance.Sphere([1, 2, 3], 0.5)
    assert isinstance(s.center, np.ndarray) and s.center.dtype == np.float64 and s.center.shape == (3,)
    np.testing.assert_array_equal(s.center, [1, 2, 3])
    assert s.radius == 0.5 and s.kind == "sphere"
    c = clearance.Capsule(np.zeros(3), (0, 0, 1), 0.1)
    np.testing.assert_array_equal(c.q, [0, 0, 1])
    R = random_rotation(np.random.default_rng(1))
    X = np.eye(4)
    X[:3, :3] = R
    X[:3, 3] = [1, 2, 3]
    b = clearance.Box(X, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(b.pose, X)
    np.testing.assert_array_equal(b.rotation, R)
    np.testing.assert_array_equal(b.center, [1, 2, 3])
    b2 = clearance.Box((R, [1, 2, 3]), [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(b2.pose, X)
    b3 = clearance.Box(R, [1, 2, 3], [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(b3.row(), b.row())
    h = clearance.Halfspace([0, 0, 2], 1.0)
    np.testing.assert_array_equal(h.normal, [0, 0, 1])  # normalised
    assert h.offset == 1.0


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: clearance.Sphere([0, 0, 0], -1.0), "radius"),
        (lambda: clearance.Sphere([0, math.nan, 0], 1.0), "centre"),
        (lambda: clearance.Sphere([0, 0], 1.0), "center"),
        (lambda: clearance.Capsule([0, 0, 0], [1, 1, math.inf], 1.0), "Capsule.q"),
        (lambda: clearance.Capsule([0, 0, 0], [1, 1, 1], math.nan), "radius"),
        (lambda: clearance.Box(np.diag([2.0, 1, 1, 1]), [1, 1, 1]), "pose"),
        (lambda: clearance.Box(np.eye(4), [1, -1, 1]), "half_extents"),
        (lambda: clearance.Box(np.eye(3), [1, 1, 1]), "Box.pose"),
        (lambda: clearance.Halfspace([0, 0, 0], 1.0), "normal"),
        (lambda: clearance.Halfspace([0, 0, 1], math.inf), "offset"),
    ],
)
def test_invalid_shapes_raise_value_error_naming_the_field(make, field):
    with pytest.raises(ValueError, match=field):
        make()


def test_two_halfspaces_are_refused():
    h = clearance.Halfspace([0, 0, 1], 0.0)
    with pytest.raises(ValueError, match="half-spaces"):
        clearance.signed_distance(h, h)
    assert not clearance.is_supported_pair(h, h)


# --- Hand-derived configurations -------------------------------------------------------------
# Each entry: name, shape A, shape B (as plain data in a base frame), expected distance,
# p_WA, p_WB, n_AB_W, all derived by hand in the comments.

def sphere(c, r):
    return ("sphere", np.array(c, float), r)


def capsule(p, q, r):
    return ("capsule", np.array(p, float), np.array(q, float), r)


def box(R, c, h):
    return ("box", np.array(R, float), np.array(c, float), np.array(h, float))


def halfspace(n, d):
    return ("halfspace", np.array(n, float), d)


def rx(a):
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def ry(a):
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


# Box tilted so that exactly one corner is lowest: R = Rx(0.3) Ry(0.4), centre at height 5,
# half extents (1, 2, 3). The lowest corner is c - R sign(R[2, :]) h and its height is
# c_z - sum_i |R[2, i]| h_i.
TILT = rx(0.3) @ ry(0.4)
TILT_H = np.array([1.0, 2.0, 3.0])
TILT_CORNER = np.array([0, 0, 5.0]) - TILT @ (np.sign(TILT[2, :]) * TILT_H)
TILT_LOW = 5.0 - np.abs(TILT[2, :]) @ TILT_H

CONFIGURATIONS = [
    # |c_B - c_A| = |(3, 4, 0)| = 5, minus the radii 1 + 0.5: 3.5 along (0.6, 0.8, 0).
    ("sphere_sphere_separated", sphere([0, 0, 0], 1.0), sphere([3, 4, 0], 0.5), 3.5,
     [0.6, 0.8, 0], [2.7, 3.6, 0], [0.6, 0.8, 0]),
    # Centres 1 apart, radii 1 + 0.5: depth 0.5; deepest points A (1,0,0), B (0.5,0,0).
    ("sphere_sphere_overlap", sphere([0, 0, 0], 1.0), sphere([1, 0, 0], 0.5), -0.5,
     [1, 0, 0], [0.5, 0, 0], [1, 0, 0]),
    # Sphere at (3,0,0) r 0.5 against the +x face (x = 1) of the box +-(1,2,3): gap 3 - 1 - 0.5.
    ("sphere_box_face", sphere([3, 0, 0], 0.5), box(np.eye(3), [0, 0, 0], [1, 2, 3]), 1.5,
     [2.5, 0, 0], [1, 0, 0], [-1, 0, 0]),
    # Sphere at (4,6,0) r 1, nearest the edge x = 1, y = 2: offset (3,4,0), length 5, gap 4.
    ("sphere_box_edge", sphere([4, 6, 0], 1.0), box(np.eye(3), [0, 0, 0], [1, 2, 3]), 4.0,
     [3.4, 5.2, 0], [1, 2, 3 * 0], [-0.6, -0.8, 0]),
    # Sphere at (3,5,9) r 2, nearest the corner (1,2,3): offset (2,3,6), length 7, gap 5.
    ("sphere_box_corner", sphere([3, 5, 9], 2.0), box(np.eye(3), [0, 0, 0], [1, 2, 3]), 5.0,
     np.array([3, 5, 9]) - 2 * np.array([2, 3, 6]) / 7, [1, 2, 3], -np.array([2, 3, 6]) / 7),
    # Sphere centre inside the box, 0.25 below the +z face (z = 3): depth 0.25 + r 0.5. Moving
    # the box by 0.75 along -z separates them, so n_AB_W = -z (as when the sphere is above it).
    ("sphere_box_inside", sphere([0.2, 0.1, 2.75], 0.5), box(np.eye(3), [0, 0, 0], [1, 2, 3]), -0.75,
     [0.2, 0.1, 2.25], [0.2, 0.1, 3.0], [0, 0, -1]),
    # Cores x in [-1,1] at z = 0 and y in [-1,1] at z = 1 cross in projection; core gap 1 along +z,
    # minus radii 0.1 + 0.2.
    ("capsule_capsule_crossing", capsule([-1, 0, 0], [1, 0, 0], 0.1), capsule([0, -1, 1], [0, 1, 1], 0.2), 0.7,
     [0, 0, 0.1], [0, 0, 0.8], [0, 0, 1]),
    # The same cores 0.1 apart: depth 0.3 - 0.1.
    ("capsule_capsule_crossing_overlap", capsule([-1, 0, 0], [1, 0, 0], 0.1),
     capsule([0, -1, 0.1], [0, 1, 0.1], 0.2), -0.2, [0, 0, 0.1], [0, 0, -0.1], [0, 0, 1]),
    # Cores that intersect at the origin: depth r_A + r_B = 0.3 along cross(x, y) = +z.
    ("capsule_capsule_cores_cross", capsule([-1, 0, 0], [1, 0, 0], 0.1), capsule([0, -1, 0], [0, 1, 0], 0.2), -0.3,
     [0, 0, 0.1], [0, 0, -0.2], [0, 0, 1]),
    # Box +-(1,2,3) centred at height 5 over the floor z <= 0: bottom face at z = 2, its centre
    # is the witness; normal from box to floor -z.
    ("box_halfspace_face", box(np.eye(3), [0, 0, 5], [1, 2, 3]), halfspace([0, 0, 1], 0.0), 2.0,
     [0, 0, 2], [0, 0, 0], [0, 0, -1]),
    # Tilted box: one lowest corner at height TILT_LOW (about 1.2).
    ("box_halfspace_corner", box(TILT, [0, 0, 5], TILT_H), halfspace([0, 0, 1], 0.0), TILT_LOW,
     TILT_CORNER, TILT_CORNER * [1, 1, 0], [0, 0, -1]),
    # The same box with the floor raised to z = 2: the corner is 2 - TILT_LOW deep.
    ("box_halfspace_corner_overlap", box(TILT, [0, 0, 5], TILT_H), halfspace([0, 0, 1], 2.0), TILT_LOW - 2.0,
     TILT_CORNER, TILT_CORNER * [1, 1, 0] + [0, 0, 2], [0, 0, -1]),
]


def build(spec, R=np.eye(3), t=np.zeros(3)):
    """The shape of `spec` moved by the rigid motion (R, t)."""
    kind = spec[0]
    if kind == "sphere":
        return clearance.Sphere(R @ spec[1] + t, spec[2])
    if kind == "capsule":
        return clearance.Capsule(R @ spec[1] + t, R @ spec[2] + t, spec[3])
    if kind == "box":
        return clearance.Box((R @ spec[1], R @ spec[2] + t), spec[3])
    n = R @ spec[1]
    return clearance.Halfspace(n, spec[2] + n @ t)


# Answers not unique, where the documented choice holds only for the exact configuration, which a
# rotated copy in floating point no longer is: the face centre of a face parallel to the plane, and
# the sign of the normal of crossing cores with coincident centres (a tie broken by rounding). Moved
# copies check the distance and the invariant.
NOT_UNIQUE = {"box_halfspace_face", "capsule_capsule_cores_cross"}


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=[c[0] for c in CONFIGURATIONS])
def test_hand_derived(config):
    name, a, b, distance, p_WA, p_WB, n_AB_W = config
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    motions = [(np.eye(3), np.zeros(3))] + [(random_rotation(rng), rng.uniform(-3, 3, 3)) for _ in range(10)]
    for k, (R, t) in enumerate(motions):
        A, B = build(a, R, t), build(b, R, t)
        r = clearance.signed_distance(A, B)
        tol = 1e-11 * (1 + np.linalg.norm(t))  # m: rounding of the motion and the kernel
        assert abs(r.distance - distance) <= tol, name
        np.testing.assert_allclose(r.p_WB - r.p_WA, r.distance * r.n_AB_W, atol=tol, err_msg=name)
        if k == 0 or name not in NOT_UNIQUE:
            np.testing.assert_allclose(r.p_WA, R @ np.asarray(p_WA, float) + t, atol=tol, err_msg=name)
            np.testing.assert_allclose(r.p_WB, R @ np.asarray(p_WB, float) + t, atol=tol, err_msg=name)
            np.testing.assert_allclose(r.n_AB_W, R @ np.asarray(n_AB_W, float), atol=tol, err_msg=name)
        # The reverse order swaps the witnesses and negates the normal: exactly for mixed pairs
        # (computed by swapping), to rounding for two shapes of one type (computed afresh).
        s = clearance.signed_distance(B, A)
        if k > 0 and name in NOT_UNIQUE:
            assert abs(s.distance - r.distance) <= tol
        elif a[0] != b[0]:
            assert s.distance == r.distance
            np.testing.assert_array_equal(s.p_WA, r.p_WB)
            np.testing.assert_array_equal(s.n_AB_W, -r.n_AB_W)
        else:
            assert abs(s.distance - r.distance) <= tol
            np.testing.assert_allclose(s.p_WA, r.p_WB, atol=tol)
            np.testing.assert_allclose(s.n_AB_W, -r.n_AB_W, atol=tol)
        # overlaps() is distance < margin.
        assert clearance.overlaps(A, B) == (distance < 0)
        assert clearance.overlaps(A, B, margin=distance + 0.01)


def test_result_invariant_and_repr():
    r = clearance.signed_distance(clearance.Sphere([0, 0, 0], 1), clearance.Sphere([3, 4, 0], 0.5))
    np.testing.assert_allclose(r.p_WB - r.p_WA, r.distance * r.n_AB_W, atol=TIGHT)
    assert "3.5" in repr(r)
    sw = r.swapped()
    np.testing.assert_array_equal(sw.p_WA, r.p_WB)
