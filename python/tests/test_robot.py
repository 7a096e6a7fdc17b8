"""load_urdf and forward_kinematics, against an oracle that reads the URDF
with xml.etree and composes the joint transforms with NumPy."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import clearance
from conftest import MOBILE_MANIPULATOR


def rpy_matrix(roll, pitch, yaw):
    """URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def axis_angle(axis, angle):
    """Rodrigues' formula."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def urdf_oracle(path, q_by_joint, X_W0):
    """Link name -> 4x4 pose in W, by walking the URDF's joints from the root."""
    root = ET.parse(path).getroot()
    joints = root.findall("joint")
    children = {j.find("child").get("link") for j in joints}
    (root_link,) = [l.get("name") for l in root.findall("link") if l.get("name") not in children]
    poses = {root_link: X_W0}
    pending = list(joints)
    while pending:
        for j in list(pending):
            parent = j.find("parent").get("link")
            if parent not in poses:
                continue
            origin = j.find("origin")
            X_PJ = np.eye(4)
            if origin is not None:
                X_PJ[:3, :3] = rpy_matrix(*map(float, origin.get("rpy", "0 0 0").split()))
                X_PJ[:3, 3] = list(map(float, origin.get("xyz", "0 0 0").split()))
            motion = np.eye(4)
            kind = j.get("type")
            if kind in ("revolute", "continuous", "prismatic"):
                axis = list(map(float, j.find("axis").get("xyz").split()))
                value = q_by_joint[j.get("name")]
                if kind == "prismatic":
                    motion[:3, 3] = np.asarray(axis) / np.linalg.norm(axis) * value
                else:
                    motion[:3, :3] = axis_angle(axis, value)
            poses[j.find("child").get("link")] = poses[parent] @ X_PJ @ motion
            pending.remove(j)
    return poses


def test_mobile_manipulator_loads(mobile_manipulator):
    m = mobile_manipulator
    assert m.name == "dual_arm_box"
    assert m.num_links == 19 and len(m.link_names) == 19
    assert m.num_positions == 14 and len(m.joint_names) == 14
    assert m.joint_names[0] == "left_joint_1" and m.joint_names[7] == "right_joint_1"
    assert len(m.all_joint_names) == m.num_joints == 18
    for limits in (m.lower_limits, m.upper_limits, m.velocity_limits):
        assert isinstance(limits, np.ndarray) and limits.shape == (14,)
    # From the URDF text: left_joint_2 is revolute with limits +-2.24 rad and 1.3963 rad/s;
    # left_joint_1 is continuous.
    i = m.joint_names.index("left_joint_2")
    assert (m.lower_limits[i], m.upper_limits[i], m.velocity_limits[i]) == (-2.24, 2.24, 1.3963)
    assert m.lower_limits[0] == -math.inf and m.upper_limits[0] == math.inf
    base = m.collisions("base_link")
    assert len(base) == 1 and base[0]["name"] == "base_box" and base[0]["source"] == "box"
    np.testing.assert_allclose(base[0]["shape"].half_extents, [0.33, 0.30, 0.15])
    shoulder = m.collisions("left_shoulder_link")[0]
    assert shoulder["source"] == "cylinder" and isinstance(shoulder["shape"], clearance.Capsule)
    assert shoulder["shape"].radius == 0.052993


def test_load_urdf_errors_name_the_file(tmp_path):
    with pytest.raises(ValueError, match="missing.urdf"):
        clearance.load_urdf(str(tmp_path / "missing.urdf"))
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r"><link name="a"><collision><geometry><sphere radius="-1"/></geometry>'
                   "</collision></link></robot>")
    with pytest.raises(ValueError, match="bad.urdf"):
        clearance.load_urdf(str(bad))


def random_configuration(model, rng):
    lower = np.where(np.isfinite(model.lower_limits), model.lower_limits, -math.pi)
    upper = np.where(np.isfinite(model.upper_limits), model.upper_limits, math.pi)
    return rng.uniform(lower, upper)


def test_forward_kinematics_matches_urdf_oracle(mobile_manipulator):
    m = mobile_manipulator
    rng = np.random.default_rng(2)
    for trial in range(5):
        q = random_configuration(m, rng)
        x, y, yaw = rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-math.pi, math.pi)
        X_W0 = np.eye(4)
        X_W0[:3, :3] = axis_angle([0, 0, 1], yaw)
        X_W0[:3, 3] = [x, y, 0]
        expected = urdf_oracle(MOBILE_MANIPULATOR, dict(zip(m.joint_names, q)), X_W0)
        for base in ((x, y, yaw), clearance.BasePose(x, y, yaw), X_W0):
            poses = clearance.forward_kinematics(m, q, base=base)
            assert poses.shape == (19, 4, 4)
            for name, X in zip(m.link_names, poses):
                # Both sides read the same URDF numbers; only the rounding of the composition differs.
                np.testing.assert_allclose(X, expected[name], atol=1e-12, err_msg=name)
    # Without a base the root is at the origin.
    np.testing.assert_array_equal(clearance.forward_kinematics(m, np.zeros(14))[0], np.eye(4))


def test_forward_kinematics_errors_name_the_field(mobile_manipulator):
    m = mobile_manipulator
    with pytest.raises(ValueError, match=r"q has 3 entries"):
        clearance.forward_kinematics(m, np.zeros(3))
    q = np.zeros(14)
    q[9] = math.nan
    with pytest.raises(ValueError, match=r"q\[9\] \(joint 'right_joint_3'\)"):
        clearance.forward_kinematics(m, q)
    with pytest.raises(ValueError, match=r"base"):
        clearance.forward_kinematics(m, np.zeros(14), base=(0, math.inf, 0))


def test_point_jacobian_matches_finite_differences(mobile_manipulator):
    m = mobile_manipulator
    rng = np.random.default_rng(4)
    q = random_configuration(m, rng)
    link = m.link_index("left_bracelet_link")
    X = clearance.forward_kinematics(m, q)[link]
    p_L = np.array([0.01, 0.02, 0.03])
    p_W = X[:3, :3] @ p_L + X[:3, 3]
    J = clearance.point_jacobian(m, q, "left_bracelet_link", p_W)
    assert J.shape == (6, 14)
    h = 1e-6
    for i in range(14):
        dq = np.zeros(14)
        dq[i] = h
        Xp = clearance.forward_kinematics(m, q + dq)[link]
        Xm = clearance.forward_kinematics(m, q - dq)[link]
        v = ((Xp[:3, :3] @ p_L + Xp[:3, 3]) - (Xm[:3, :3] @ p_L + Xm[:3, 3])) / (2 * h)
        np.testing.assert_allclose(J[:3, i], v, atol=1e-8)


def test_default_robot_with_its_srdf():
    from conftest import DEFAULT_ROBOT

    bare = clearance.load_urdf(str(DEFAULT_ROBOT))
    model = clearance.load_urdf(str(DEFAULT_ROBOT), srdf=str(DEFAULT_ROBOT.with_suffix(".srdf")), strict_srdf=True)
    # The SRDF only adds pairs: adjacency is the model's own.
    assert len(model.disabled_pairs) > len(bare.disabled_pairs)
    assert set(map(tuple, bare.disabled_pairs)) <= set(map(tuple, model.disabled_pairs))
    torso = model.position_index("torso_lift_joint")
    assert 0 <= torso < model.num_positions
    assert model.home_configuration().shape == (model.num_positions,)
    monitor = clearance.Monitor(model)
    assert monitor.arm_names == ["left", "right"]
    with pytest.raises(ValueError, match="no joint named 'nope'"):
        model.position_index("nope")


def test_srdf_naming_unknown_links_warns_or_refuses(tmp_path):
    from conftest import DEFAULT_ROBOT

    srdf = tmp_path / "variant.srdf"
    srdf.write_text('<robot name="x"><disable_collisions link1="base_link" link2="gripper_of_a_variant"/></robot>')
    with pytest.warns(UserWarning, match="gripper_of_a_variant"):
        clearance.load_urdf(str(DEFAULT_ROBOT), srdf=str(srdf))
    with pytest.raises(ValueError, match="unknown link 'gripper_of_a_variant'"):
        clearance.load_urdf(str(DEFAULT_ROBOT), srdf=str(srdf), strict_srdf=True)
