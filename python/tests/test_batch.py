"""signed_distance_batch against the single calls, row by row, bit for bit."""

import math

import numpy as np
import pytest

import clearance
from conftest import SUPPORTED_PAIRS, random_shape

ROWS = 40


def from_row(kind, row):
    """The shape a batch row stands for, built from the documented layout."""
    if kind == "sphere":
        return clearance.Sphere(row[0:3], row[3])
    if kind == "capsule":
        return clearance.Capsule(row[0:3], row[3:6], row[6])
    if kind == "box":
        return clearance.Box((row[3:12].reshape(3, 3), row[0:3]), row[12:15])
    return clearance.Halfspace(row[0:3], row[3])


def rows(rng, kind, n):
    return np.array([random_shape(rng, kind).row() for _ in range(n)])


def assert_rows_equal_singles(kind_a, A, kind_b, B, out):
    n = max(len(A), len(B))
    assert out["distance"].shape == (n,)
    for key in ("p_WA", "p_WB", "n_AB_W"):
        assert out[key].shape == (n, 3) and out[key].dtype == np.float64
    for i in range(n):
        a = from_row(kind_a, A[i if len(A) > 1 else 0])
        b = from_row(kind_b, B[i if len(B) > 1 else 0])
        r = clearance.signed_distance(a, b)
        assert out["distance"][i] == r.distance, (kind_a, kind_b, i)
        np.testing.assert_array_equal(out["p_WA"][i], r.p_WA)
        np.testing.assert_array_equal(out["p_WB"][i], r.p_WB)
        np.testing.assert_array_equal(out["n_AB_W"][i], r.n_AB_W)


@pytest.mark.parametrize("kind_a, kind_b", SUPPORTED_PAIRS, ids=[f"{a}-{b}" for a, b in SUPPORTED_PAIRS])
def test_batch_equals_single_calls(kind_a, kind_b):
    rng = np.random.default_rng([SUPPORTED_PAIRS.index((kind_a, kind_b)), 3])
    A, B = rows(rng, kind_a, ROWS), rows(rng, kind_b, ROWS)
    assert_rows_equal_singles(kind_a, A, kind_b, B, clearance.signed_distance_batch(kind_a, A, kind_b, B))
    # Broadcast: one row of B (1 x k or k values) against every row of A, and the other way round.
    assert_rows_equal_singles(kind_a, A, kind_b, B[:1], clearance.signed_distance_batch(kind_a, A, kind_b, B[:1]))
    assert_rows_equal_singles(kind_a, A, kind_b, B[:1], clearance.signed_distance_batch(kind_a, A, kind_b, B[0]))
    assert_rows_equal_singles(kind_a, A[:1], kind_b, B, clearance.signed_distance_batch(kind_a, A[:1], kind_b, B))


def test_batch_accepts_lists_and_empty_input():
    out = clearance.signed_distance_batch("sphere", [[0, 0, 0, 1]], "sphere", [[3, 4, 0, 0.5]])
    assert out["distance"][0] == 3.5
    empty = clearance.signed_distance_batch("sphere", np.zeros((0, 4)), "box", np.zeros((0, 15)))
    assert empty["distance"].shape == (0,) and empty["p_WA"].shape == (0, 3)


def test_batch_errors_name_row_and_field():
    A = rows(np.random.default_rng(5), "capsule", 10)
    B = rows(np.random.default_rng(6), "box", 10)
    bad = A.copy()
    bad[7, 6] = -0.1
    with pytest.raises(ValueError, match=r"A row 7 \(capsule\): Capsule.radius"):
        clearance.signed_distance_batch("capsule", bad, "box", B)
    bad_box = B.copy()
    bad_box[4, 3] = 2.0  # R[0, 0]: no longer a rotation
    with pytest.raises(ValueError, match=r"B row 4 \(box\): Box.pose"):
        clearance.signed_distance_batch("capsule", A, "box", bad_box)
    nan_b = B.copy()
    nan_b[2, 0] = math.nan
    with pytest.raises(ValueError, match=r"B row 2"):
        clearance.signed_distance_batch("capsule", A, "box", nan_b)
    with pytest.raises(ValueError, match=r"must be N x 7"):
        clearance.signed_distance_batch("capsule", A[:, :6], "box", B)
    with pytest.raises(ValueError, match=r"kind_b is 'cube'"):
        clearance.signed_distance_batch("capsule", A, "cube", B)
    with pytest.raises(ValueError, match=r"10 rows and B 3"):
        clearance.signed_distance_batch("capsule", A, "box", B[:3])
    with pytest.raises(ValueError, match=r"half-spaces"):
        clearance.signed_distance_batch("halfspace", [[0, 0, 1, 0]], "halfspace", [[0, 0, 1, 1]])
    with pytest.raises(ValueError, match=r"cannot be converted"):
        clearance.signed_distance_batch("sphere", "not numbers", "sphere", [[0, 0, 0, 1]])
