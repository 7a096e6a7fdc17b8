"""Point clouds and shape sets as monitor obstacles, from NumPy, against a
brute-force minimum over signed_distance of every arm element shape and
every point sphere (no tree)."""

import math

import numpy as np
import pytest

import clearance
from test_robot import random_configuration

SAME_KERNEL = 1e-12


def brute_force_min(monitor, shapes, links):
    best = math.inf
    for link in links:
        for e in range(len(monitor.model.collisions(link))):
            element = monitor.element_shape(link, e)
            for s in shapes:
                best = min(best, clearance.signed_distance(element, s).distance)
    return best


@pytest.fixture()
def monitor(mobile_manipulator):
    return clearance.Monitor(mobile_manipulator)


def arm_links(monitor):
    model = monitor.model
    return [name for name in model.link_names if model.collisions(name) and monitor.arm_of_link(name) is not None]


def test_set_point_cloud_equals_brute_force(monitor, mobile_manipulator):
    rng = np.random.default_rng(4)
    points = rng.uniform([-1.2, -1.2, 0.0], [1.2, 1.2, 1.6], size=(400, 3))
    monitor.set_point_cloud(points, 0.02, name="camera")
    assert monitor.obstacle_sets == ["camera"]
    spheres = [clearance.Sphere(p, 0.02) for p in points]
    for _ in range(3):
        monitor.update(random_configuration(mobile_manipulator, rng), (0.1, -0.1, 0.4))
        pair = monitor.closest("arm_obstacle")
        assert pair.distance == pytest.approx(brute_force_min(monitor, spheres, arm_links(monitor)), abs=SAME_KERNEL)
        assert pair.b.kind == "set_element"
        assert pair.b.obstacle_set == "camera"
        # The named point is the one at that distance.
        hit = clearance.Sphere(points[pair.b.set_element], 0.02)
        shape = monitor.element_shape(pair.a.link, pair.a.element)
        assert clearance.signed_distance(shape, hit).distance == pytest.approx(pair.distance, abs=SAME_KERNEL)
    matrices = monitor.distance_matrices()
    assert matrices["link_obstacle"].shape[1] == 1


def test_sensor_frame_points(monitor):
    # Points given in a sensor frame 1 m above the world origin, yawed by 90 degrees.
    X_WS = np.eye(4)
    X_WS[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    X_WS[2, 3] = 1.0
    points_S = np.array([[2.0, 0.0, 0.5]])
    monitor.set_point_cloud(points_S, 0.0, name="head", X_WS=X_WS)
    cloud = monitor._obstacle_sets["head"]
    assert np.allclose(cloud.point(0), [0.0, 2.0, 1.5], atol=1e-15)


def test_replacing_and_detaching(monitor):
    monitor.set_point_cloud(np.array([[0.0, 0.0, 3.0]]), 0.1)
    first = monitor.closest("arm_obstacle").distance
    monitor.set_point_cloud(np.array([[0.0, 0.0, 2.5]]), 0.1)  # same set, replaced
    assert monitor.obstacle_sets == ["point_cloud"]
    second = monitor.closest("arm_obstacle").distance
    expected = brute_force_min(monitor, [clearance.Sphere([0.0, 0.0, 2.5], 0.1)], arm_links(monitor))
    assert second == pytest.approx(expected, abs=SAME_KERNEL)
    assert first - 0.5 - 1e-12 <= second < first  # the point came 0.5 m nearer
    monitor.attach_obstacle_set("point_cloud", None)
    assert not monitor.closest("arm_obstacle").found


def test_shape_set(monitor):
    boxes = [clearance.Box((np.eye(3), [x, 0.0, 2.0]), [0.05, 0.05, 0.05]) for x in (-2.0, 0.0, 2.0)]
    monitor.attach_obstacle_set("map", clearance.ShapeSet(boxes))
    pair = monitor.closest("arm_obstacle")
    assert pair.b.set_element == 1
    assert pair.distance == pytest.approx(brute_force_min(monitor, boxes, arm_links(monitor)), abs=SAME_KERNEL)


def test_bad_clouds_raise(monitor):
    with pytest.raises(ValueError, match=r"points: expected shape \(N, 3\)"):
        monitor.set_point_cloud(np.zeros((4, 2)), 0.0)
    with pytest.raises(ValueError, match="radius"):
        monitor.set_point_cloud(np.zeros((4, 3)), -1.0)
    with pytest.raises(ValueError, match="X_WS"):
        bad = np.eye(4)
        bad[0, 0] = 2.0
        monitor.set_point_cloud(np.zeros((4, 3)), 0.0, X_WS=bad)
    cloud = clearance.PointCloud(np.array([[np.nan, 0, 0], [0, 0, 1.0]]), 0.0)
    assert cloud.size == 1 and cloud.dropped_points == 1
