"""Dmp, obstacle_term, the base controller and the scenario simulator."""

import math

import numpy as np
import pytest

import clearance
from conftest import SCENARIOS_DIR


def minimum_jerk(x0, g, duration, dt):
    """The demonstration: x0 + (g - x0)(10 s^3 - 15 s^4 + 6 s^5), s = t / duration."""
    t = np.arange(0.0, duration + dt / 2, dt)
    s = (t / duration)[:, None]
    return x0 + (np.asarray(g) - x0) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def rollout(dmp, dt, steps):
    out = [dmp.position.copy()]
    for _ in range(steps):
        dmp.step(dt)
        out.append(dmp.position.copy())
    return np.array(out)


def test_dmp_reproduces_the_demonstration_and_reaches_its_goal():
    x0, g = np.array([0.1, -0.2]), np.array([0.5, 0.3])
    dt = 0.002
    demo = minimum_jerk(x0, g, 1.0, dt)
    dmp = clearance.Dmp(2, K=150.0, basis_functions=30)
    dmp.learn(demo, dt)
    assert dmp.tau == pytest.approx(1.0)
    np.testing.assert_array_equal(dmp.start, x0)
    np.testing.assert_array_equal(dmp.goal, g)
    path = rollout(dmp, dt, len(demo) - 1)
    # Locally weighted regression on 30 bases follows a smooth demonstration to within
    # 1 % of the 0.64 m motion.
    assert np.max(np.linalg.norm(path - demo, axis=1)) < 0.0064
    rollout(dmp, dt, 2 * len(demo))
    assert np.linalg.norm(dmp.position - g) < 1e-3
    assert dmp.converged(1e-3)
    assert 0 < dmp.phase < math.exp(-4.0 * 2.9)


def test_dmp_follows_a_moved_goal():
    dt = 0.002
    dmp = clearance.Dmp(3)
    dmp.learn(minimum_jerk(np.zeros(3), [1.0, 0.0, 0.0], 1.0, dt), dt)
    dmp.reset(np.zeros(3), [1.0, 0.0, 0.0])
    rollout(dmp, dt, 200)
    dmp.set_goal([0.5, 0.5, 0.2])
    rollout(dmp, dt, 3000)
    np.testing.assert_allclose(dmp.position, [0.5, 0.5, 0.2], atol=1e-3)


def test_dmp_errors_name_the_field():
    with pytest.raises(ValueError, match="dimensions"):
        clearance.Dmp(0)
    with pytest.raises(ValueError, match="K"):
        clearance.Dmp(1, K=-1.0)
    dmp = clearance.Dmp(2)
    with pytest.raises(ValueError, match="positions"):
        dmp.learn(np.zeros((2, 2)), 0.01)
    with pytest.raises(ValueError, match="positions"):
        dmp.learn(np.zeros((10, 3)), 0.01)
    with pytest.raises(ValueError, match="dt"):
        dmp.learn(np.zeros((10, 2)), 0.0)
    with pytest.raises(ValueError, match="goal"):
        dmp.set_goal([1.0, math.nan])
    with pytest.raises(ValueError, match="refused"):
        dmp.step(-0.1)


def test_obstacle_term_hand_derived():
    # v = +x, obstacle at 45 degrees on the +y side: phi = pi/4, the term is perpendicular to v,
    # along -y (turning away), of length gamma |v| phi exp(-beta phi); gate 1 at distance <= 0.
    gamma, beta = 35.0, 2.0
    p = clearance.obstacle_term([0, 0, 0], [2, 0, 0], [1, 1, 0], 0.0, gamma=gamma, beta=beta, influence_distance=0.3)
    length = gamma * 2 * (math.pi / 4) * math.exp(-beta * math.pi / 4)
    np.testing.assert_allclose(p, [0, -length, 0], atol=1e-12)
    # Half the gate distance: g = (1 + cos(pi / 2)) / 2 = 1/2.
    half = clearance.obstacle_term([0, 0, 0], [2, 0, 0], [1, 1, 0], 0.15, gamma=gamma, beta=beta,
                                   influence_distance=0.3)
    np.testing.assert_allclose(half, p / 2, atol=1e-12)
    assert clearance.obstacle_gate(0.3, 0.3) == 0.0
    # Head-on, standing still, beyond the gate: no steering.
    for args in (([0, 0, 0], [1, 0, 0], [1, 0, 0], 0.1), ([0, 0, 0], [0, 0, 0], [1, 1, 0], 0.1),
                 ([0, 0, 0], [1, 0, 0], [1, 1, 0], math.inf)):
        np.testing.assert_array_equal(clearance.obstacle_term(*args), [0, 0, 0])
    with pytest.raises(ValueError, match="gamma"):
        clearance.obstacle_term([0, 0, 0], [1, 0, 0], [1, 1, 0], 0.1, gamma=-1.0)


def test_integrate_unicycle_hand_derived():
    line = clearance.integrate_unicycle((0, 0, 0), (1.0, 0.0), 2.0)
    assert (line.x, line.y, line.yaw) == pytest.approx((2.0, 0.0, 0.0), abs=1e-15)
    # A quarter circle of radius v / omega = 2 / pi, counter-clockwise from the origin facing +x.
    arc = clearance.integrate_unicycle(clearance.BasePose(0, 0, 0), clearance.BaseCommand(1.0, math.pi / 2), 1.0)
    r = 2 / math.pi
    assert (arc.x, arc.y, arc.yaw) == pytest.approx((r, r, math.pi / 2), abs=1e-14)


def test_base_controller_reaches_the_goal():
    controller = clearance.BaseController(max_linear_velocity=0.4)
    assert controller.parameters.max_linear_velocity == 0.4
    pose, goal, dt = clearance.BasePose(0, 0, 0), (1.0, 0.5, 0.3), 0.01
    for _ in range(3000):
        command = controller.step(pose, goal, [], dt)
        assert abs(command.linear) <= 0.4 + 1e-12
        pose = clearance.integrate_unicycle(pose, command, dt)
        if controller.status == "reached":
            break
    assert controller.status == "reached" and controller.reached(pose, goal)
    with pytest.raises(ValueError, match="unknown parameter 'speed'"):
        clearance.BaseController(speed=1.0)
    with pytest.raises(ValueError, match="max_linear_velocity"):
        clearance.BaseController(max_linear_velocity=-1.0)


def test_base_controller_is_pushed_by_a_monitor_pair(mobile_manipulator):
    monitor = clearance.Monitor(mobile_manipulator)
    monitor.add_obstacle(clearance.Sphere([0.0, 0.6, 0.15], 0.1))  # left of the base, 0.2 m from its side
    pair = monitor.closest("base_obstacle")
    push = clearance.base_repulsion(pair)
    assert push.distance == pytest.approx(0.6 - 0.3 - 0.1, abs=1e-12)
    controller = clearance.BaseController()
    controller.step((0, 0, 0), (0, 0, 0), [pair], 0.01)
    assert controller.last_field[1] < 0  # pushed away from the obstacle, toward -y


def test_scenario_gamma35_reaches_and_gamma0_collides():
    ok = clearance.Simulator(clearance.load_scenario(str(SCENARIOS_DIR / "single_arm_gamma35.yaml"))).run()
    assert ok["reached_goal"] is True and ok["collided"] is False
    assert ok["final_error_m"] <= 0.01 and ok["min_clearance_m"] > 0
    assert set(ok["min_clearance_by_class_m"]) == {"self", "arm_arm", "arm_base", "arm_obstacle", "base_obstacle"}
    assert ok["min_clearance_by_class_m"]["arm_arm"] == math.inf  # one arm
    assert ok["steps"] > 0
    bad = clearance.Simulator(str(SCENARIOS_DIR / "single_arm_gamma0.yaml")).run()
    assert bad["collided"] is True and bad["reached_goal"] is False
    assert bad["collision_pair"] and bad["min_clearance_m"] < 0


def test_scenario_errors_name_the_file(tmp_path):
    with pytest.raises(ValueError, match="missing.yaml"):
        clearance.load_scenario(str(tmp_path / "missing.yaml"))
