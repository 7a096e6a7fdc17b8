"""The monitor through Python against a brute-force minimum over
signed_distance of the world-frame element shapes and the obstacles, with the
pairs to check derived here from the model (adjacent, disabled and rigidly
joined links skipped)."""

import math

import numpy as np
import pytest

import clearance
from conftest import random_rotation
from test_robot import random_configuration

CLASSES = ("self", "arm_arm", "arm_base", "arm_obstacle", "base_obstacle")
# m: the monitor and the brute force call the same kernels, perhaps with the
# two shapes of a robot pair in the other order (a few ulps apart).
SAME_KERNEL = 1e-12


def obstacles():
    rng = np.random.default_rng(8)
    return [
        clearance.Sphere([0.6, 0.2, 0.8], 0.1),
        clearance.Box((random_rotation(rng), [0.5, -0.4, 0.6]), [0.1, 0.15, 0.2]),
        clearance.Capsule([0.8, -0.5, 0.2], [0.8, 0.5, 1.0], 0.05),
        clearance.Sphere([-0.6, 0.0, 0.3], 0.2),
        clearance.Halfspace([0, 0, 1], -0.01),  # the floor, 1 cm below the base
    ]


@pytest.fixture()
def scene(mobile_manipulator):
    monitor = clearance.Monitor(mobile_manipulator)
    handles = [monitor.add_obstacle(o) for o in obstacles()]
    return monitor, handles


def rigid_groups(model):
    """Link name -> group id, links joined by fixed joints sharing a group (union-find)."""
    parent = {name: name for name in model.link_names}

    def find(x):
        while parent[x] != x:
            x = parent[x]
        return x

    for joint in model.joints:
        if joint["type"] == "fixed":
            parent[find(joint["child"])] = find(joint["parent"])
    return {name: find(name) for name in model.link_names}


def pairs_to_check(model):
    names = model.link_names
    group = rigid_groups(model)
    adjacent = {frozenset((j["parent"], j["child"])) for j in model.joints}
    disabled = {frozenset((names[i], names[j])) for i, j in model.disabled_pairs}
    with_geometry = [n for n in names if model.collisions(n)]
    pairs = []
    for i, a in enumerate(with_geometry):
        for b in with_geometry[i + 1:]:
            key = frozenset((a, b))
            if key in adjacent or key in disabled or group[a] == group[b]:
                continue
            pairs.append((a, b))
    return pairs


def robot_class(monitor, a, b):
    arm_a, arm_b = monitor.arm_of_link(a), monitor.arm_of_link(b)
    if arm_a == arm_b:
        return "self"  # one arm, or both in the base
    if arm_a is None or arm_b is None:
        return "arm_base"
    return "arm_arm"


def brute_force(monitor, handles):
    """Every pair: (class, link a, element a, link b or obstacle handle, element b or None, result)."""
    model = monitor.model
    out = []
    for a, b in pairs_to_check(model):
        for ea in range(len(model.collisions(a))):
            for eb in range(len(model.collisions(b))):
                r = clearance.signed_distance(monitor.element_shape(a, ea), monitor.element_shape(b, eb))
                out.append((robot_class(monitor, a, b), a, ea, b, eb, r))
    for link in model.link_names:
        for e in range(len(model.collisions(link))):
            shape = monitor.element_shape(link, e)
            cls = "base_obstacle" if monitor.arm_of_link(link) is None else "arm_obstacle"
            for h in handles:
                obstacle = monitor.obstacle(h)
                out.append((cls, link, e, h, None, clearance.signed_distance(shape, obstacle)))
    return out


def test_robot_grouping(scene, mobile_manipulator):
    monitor, handles = scene
    assert monitor.arm_names == ["left", "right"]
    for name in mobile_manipulator.link_names:
        expected = "left" if name.startswith("left_") else "right" if name.startswith("right_") else None
        assert monitor.arm_of_link(name) == expected, name
    assert monitor.base_links == ["base_link"]
    assert monitor.num_obstacles == 5 and monitor.obstacle_handles == handles
    # The monitor checks exactly the link pairs derived here.
    assert sorted(monitor.checked_link_pairs()) == sorted(pairs_to_check(mobile_manipulator))


def test_queries_equal_brute_force(scene, mobile_manipulator):
    monitor, handles = scene
    rng = np.random.default_rng(9)
    for trial in range(6):
        q = random_configuration(mobile_manipulator, rng)
        base = (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-math.pi, math.pi))
        monitor.update(q, base=base)
        # Element shapes follow the links: the base box sits at the base pose.
        X_W0 = clearance.BasePose(*base).matrix()
        box = monitor.element_shape("base_link", 0)
        np.testing.assert_allclose(box.center, X_W0[:3, :3] @ [0, 0, 0.15] + X_W0[:3, 3], atol=1e-15)

        pairs = brute_force(monitor, handles)
        by_class = monitor.closest_by_class()
        assert set(by_class) == set(CLASSES)
        for cls in CLASSES:
            of_class = [p for p in pairs if p[0] == cls]
            got = by_class[cls]
            assert got.pair_class == cls
            if not of_class:
                assert not got.found and got.distance == math.inf
                continue
            best = min(of_class, key=lambda p: p[5].distance)
            assert abs(got.distance - best[5].distance) <= SAME_KERNEL, cls
            assert monitor.closest(cls).distance == got.distance
            # The named bodies are the brute-force pair (in either order for robot pairs).
            assert got.found and got.a.kind == "link"
            if best[4] is None:
                assert (got.a.link, got.a.element, got.b.kind, got.b.obstacle) == (best[1], best[2], "obstacle", best[3])
                np.testing.assert_allclose(got.p_WA, best[5].p_WA, atol=SAME_KERNEL)
                np.testing.assert_allclose(got.n_AB_W, best[5].n_AB_W, atol=SAME_KERNEL)
                assert monitor.body_name(got.b) == f"obstacle {best[3]}"
            else:
                assert {(got.a.link, got.a.element), (got.b.link, got.b.element)} == {(best[1], best[2]), (best[3], best[4])}
            np.testing.assert_allclose(got.p_WB - got.p_WA, got.distance * got.n_AB_W, atol=1e-12)
        overall = min(pairs, key=lambda p: p[5].distance)[5].distance
        assert abs(monitor.closest().distance - overall) <= SAME_KERNEL

        # closest_per_link: the minimum over every pair touching the link, the link as body a.
        per_link = monitor.closest_per_link()
        assert len(per_link) == 19
        for name, got in zip(mobile_manipulator.link_names, per_link):
            involving = [p[5].distance for p in pairs if p[1] == name or p[3] == name]
            if not involving:
                assert not got.found
                continue
            assert got.a.link == name and abs(got.distance - min(involving)) <= SAME_KERNEL

        # pairs_within: the same count as the brute force (thresholds away from any distance).
        distances = np.sort([p[5].distance for p in pairs])
        for d in (0.0, 0.05, 0.2):
            if np.min(np.abs(distances - d)) < 1e-9:
                continue
            within = monitor.pairs_within(d)
            assert len(within) == int(np.sum(distances <= d)), d
            assert all(p.distance <= d for p in within)

        # distance_matrices: per-link minima, +inf where no pair is checked.
        matrices = monitor.distance_matrices()
        names = mobile_manipulator.link_names
        lo = matrices["link_obstacle"]
        assert lo.shape == (19, 5)
        for (cls, a, ea, b, eb, r) in pairs:
            if eb is None:
                i, k = names.index(a), handles.index(b)
                assert lo[i, k] <= r.distance + SAME_KERNEL
        for i, name in enumerate(names):
            for k, h in enumerate(handles):
                vals = [p[5].distance for p in pairs if p[4] is None and p[1] == name and p[3] == h]
                expected = min(vals) if vals else math.inf
                assert lo[i, k] == expected or abs(lo[i, k] - expected) <= SAME_KERNEL
        ll = matrices["link_link"]
        assert ll.shape == (19, 19) and np.array_equal(ll, ll.T)
        checked = {frozenset(p) for p in pairs_to_check(mobile_manipulator)}
        for i, a in enumerate(names):
            for j, b in enumerate(names):
                if frozenset((a, b)) not in checked:
                    assert ll[i, j] == math.inf
                else:
                    vals = [p[5].distance for p in pairs if p[4] is not None and {p[1], p[3]} == {a, b}]
                    assert abs(ll[i, j] - min(vals)) <= SAME_KERNEL
        np.testing.assert_array_equal(matrices["base_obstacle"], lo[[0], :])


def test_obstacles_move_and_go(scene):
    monitor, handles = scene
    far = clearance.Sphere([10, 10, 10], 0.1)
    for h in handles[:4]:
        monitor.move_obstacle(h, far)
    monitor.remove_obstacle(handles[4])
    assert monitor.num_obstacles == 4 and not monitor.contains(handles[4])
    arm = monitor.closest("arm_obstacle")
    assert arm.found and arm.b.obstacle in handles[:4]
    assert abs(arm.distance - min(clearance.signed_distance(monitor.element_shape(l, 0), far).distance
                                  for l in monitor.model.link_names
                                  if monitor.arm_of_link(l) and monitor.model.collisions(l))) <= SAME_KERNEL
    with pytest.raises(ValueError, match=f"obstacle {handles[4]}"):
        monitor.remove_obstacle(handles[4])
    with pytest.raises(ValueError, match="does not exist"):
        monitor.move_obstacle(999, far)


def test_bad_updates_raise_and_change_nothing(scene):
    monitor, _ = scene
    before = monitor.closest().distance
    with pytest.raises(ValueError, match=r"q has 13 values"):
        monitor.update(np.zeros(13))
    q = np.zeros(14)
    q[3] = math.nan
    with pytest.raises(ValueError, match=r"q\[3\] \(joint left_joint_4\)"):
        monitor.update(q)
    with pytest.raises(ValueError, match=r"base pose"):
        monitor.update(np.zeros(14), base=(0.0, math.nan, 0.0))
    with pytest.raises(ValueError, match=r"base \(x, y, yaw\)"):
        monitor.update(np.zeros(14), base=(0.0, 1.0))
    with pytest.raises(ValueError, match="pair_class"):
        monitor.closest("arms")
    assert monitor.closest().distance == before


def test_class_minimums_batch_equals_loop(scene, mobile_manipulator):
    monitor, _ = scene
    rng = np.random.default_rng(12)
    n = 25
    Q = np.array([random_configuration(mobile_manipulator, rng) for _ in range(n)])
    bases = np.column_stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n), rng.uniform(-3, 3, n)])
    batch = monitor.class_minimums_batch(Q, bases)
    assert batch.shape == (n, 5)
    for i in range(n):
        monitor.update(Q[i], base=bases[i])
        by_class = monitor.closest_by_class()
        np.testing.assert_array_equal(batch[i], [by_class[c].distance for c in CLASSES])
    assert clearance.PAIR_CLASSES == CLASSES
    # One base row for all, and no base at all.
    one = monitor.class_minimums_batch(Q[:3], bases[0])
    for i in range(3):
        monitor.update(Q[i], base=bases[0])
        np.testing.assert_array_equal(one[i], [monitor.closest(c).distance for c in CLASSES])
    zero = monitor.class_minimums_batch(Q[:2])
    monitor.update(Q[1])
    np.testing.assert_array_equal(zero[1], [monitor.closest(c).distance for c in CLASSES])
    # Without obstacles the obstacle classes are +inf.
    bare = clearance.Monitor(mobile_manipulator)
    assert np.all(np.isinf(bare.class_minimums_batch(Q[:2])[:, 3:]))


def test_class_minimums_batch_errors(scene):
    monitor, _ = scene
    Q = np.zeros((4, 14))
    Q[2, 5] = math.inf
    with pytest.raises(ValueError, match=r"Q\[2, 5\] \(joint left_joint_6\)"):
        monitor.class_minimums_batch(Q)
    with pytest.raises(ValueError, match=r"Q: expected shape \(N, 14\)"):
        monitor.class_minimums_batch(np.zeros((4, 13)))
    bases = np.zeros((4, 3))
    bases[1, 2] = math.nan
    with pytest.raises(ValueError, match=r"bases\[1\]"):
        monitor.class_minimums_batch(np.zeros((4, 14)), bases)
    with pytest.raises(ValueError, match=r"bases: expected shape \(4, 3\)"):
        monitor.class_minimums_batch(np.zeros((4, 14)), np.zeros((3, 3)))


def test_explicit_arms(mobile_manipulator):
    monitor = clearance.Monitor(mobile_manipulator, arms={"l": "left_base_link", "r": "right_base_link"})
    assert monitor.arm_names == ["l", "r"]
    with pytest.raises(ValueError, match="nowhere"):
        clearance.Monitor(mobile_manipulator, arms=[("x", "nowhere")])
