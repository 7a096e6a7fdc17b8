"""Our kernels against two independent engines: the exact long-double
reference on random pairs of every type, and FCL on separated pairs whose
FCL answer is closed form."""

import numpy as np
import pytest

import clearance
from conftest import SUPPORTED_PAIRS, random_shape

# m: the published accuracy of the kernels against the reference (README:
# validation fails above 1e-9 m), for shapes of 0.05-1 m within 1 m.
REFERENCE_TOLERANCE = 1e-9
# m: FCL's GST_INDEP closed forms for these pairs are exact to rounding.
FCL_TOLERANCE = 1e-9
PAIRS_PER_TYPE = 150


@pytest.mark.parametrize("kind_a, kind_b", SUPPORTED_PAIRS, ids=[f"{a}-{b}" for a, b in SUPPORTED_PAIRS])
def test_kernels_match_reference(kind_a, kind_b):
    rng = np.random.default_rng([SUPPORTED_PAIRS.index((kind_a, kind_b)), 7])
    separated = penetrating = 0
    for i in range(PAIRS_PER_TYPE):
        a = random_shape(rng, kind_a)
        b = random_shape(rng, kind_b)
        ours = clearance.signed_distance(a, b)
        ref = clearance.reference.signed_distance(a, b)
        assert abs(ours.distance - ref.distance) <= REFERENCE_TOLERANCE, (i, a, b, ours, ref)
        # Invariant p_WB - p_WA = distance * n_AB_W and a unit normal.
        np.testing.assert_allclose(ours.p_WB - ours.p_WA, ours.distance * ours.n_AB_W, atol=1e-12)
        assert abs(np.linalg.norm(ours.n_AB_W) - 1.0) <= 1e-12
        # Witnesses on the surfaces, as the reference measures them.
        assert abs(clearance.reference.point_signed_distance(a, ours.p_WA)) <= REFERENCE_TOLERANCE
        assert abs(clearance.reference.point_signed_distance(b, ours.p_WB)) <= REFERENCE_TOLERANCE
        if ref.distance > 1e-6:
            separated += 1
        else:
            penetrating += 1
    # The generator covers both regimes for every pair type.
    assert separated > 0 and penetrating > 0


FCL_PAIRS = [("sphere", "sphere"), ("sphere", "capsule"), ("capsule", "capsule"), ("sphere", "box")]


@pytest.mark.parametrize("kind_a, kind_b", FCL_PAIRS, ids=[f"{a}-{b}" for a, b in FCL_PAIRS])
def test_kernels_match_fcl_on_separated_pairs(kind_a, kind_b):
    rng = np.random.default_rng([FCL_PAIRS.index((kind_a, kind_b)), 11])
    checked = 0
    while checked < 100:
        a = random_shape(rng, kind_a, spread=2.0)
        b = random_shape(rng, kind_b, spread=2.0)
        # The independent reference decides which pairs are clearly separated.
        if clearance.reference.signed_distance(a, b).distance < 1e-3:
            continue
        ours = clearance.signed_distance(a, b)
        theirs = clearance.fcl.distance(a, b)
        assert abs(ours.distance - theirs.distance) <= FCL_TOLERANCE, (a, b, ours, theirs)
        np.testing.assert_allclose(ours.p_WA, theirs.p_WA, atol=1e-6)
        np.testing.assert_allclose(ours.p_WB, theirs.p_WB, atol=1e-6)
        checked += 1


def test_fcl_refuses_unsafe_pairs():
    floor = clearance.Halfspace([0, 0, 1], 0.0)
    ball = clearance.Sphere([0, 0, 1], 0.5)
    with pytest.raises(ValueError, match="half-space"):
        clearance.fcl.distance(ball, floor)
    with pytest.raises(ValueError, match="overlap"):
        clearance.fcl.distance(ball, clearance.Sphere([0, 0, 1.2], 0.5))
    assert clearance.fcl.collide(clearance.Sphere([0, 0, 0.2], 0.5), floor)
    assert not clearance.fcl.collide(ball, floor)


def test_submodules_import():
    """Both import spellings work, each submodule exposes its documented
    functions, and a call through each gives a hand-derived answer."""
    import clearance.reference as reference
    from clearance.fcl import collide, distance

    assert {"signed_distance", "point_signed_distance"} <= set(dir(reference))
    assert {"distance", "collide"} <= set(dir(clearance.fcl))

    # Unit ball at the origin, ball of radius 0.5 at x = 3: 3 - 1 - 0.5 apart,
    # witnesses on the x axis, normal +x.
    ball = clearance.Sphere([0, 0, 0], 1.0)
    other = clearance.Sphere([3, 0, 0], 0.5)
    r = reference.signed_distance(ball, other)
    assert r.distance == pytest.approx(1.5, abs=1e-12)
    np.testing.assert_allclose(r.p_WA, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r.p_WB, [2.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r.n_AB_W, [1, 0, 0], atol=1e-12)
    # A 2 x 4 x 6 box at the origin: 2 above its top face, 0.5 inside its +x face.
    box = clearance.Box((np.eye(3), [0, 0, 0]), [1, 2, 3])
    assert reference.point_signed_distance(box, [0, 0, 5]) == pytest.approx(2.0, abs=1e-12)
    assert reference.point_signed_distance(box, [0.5, 0, 0]) == pytest.approx(-0.5, abs=1e-12)

    # FCL: a capsule on the z axis (core 0..2, radius 0.5) and a ball of
    # radius 0.5 at (3, 0, 1) beside the core's middle: 3 - 0.5 - 0.5.
    capsule = clearance.Capsule([0, 0, 0], [0, 0, 2], 0.5)
    assert distance(capsule, clearance.Sphere([3, 0, 1], 0.5)).distance == pytest.approx(2.0, abs=FCL_TOLERANCE)
    # Unit balls 1.5 apart overlap, 2.5 apart do not.
    assert collide(ball, clearance.Sphere([1.5, 0, 0], 1.0))
    assert not collide(ball, clearance.Sphere([2.5, 0, 0], 1.0))
