"""clearance.view: the robot page's scene holds every collision element and,
for each configuration a slider offers, the monitor's closest pair of each
class as the Python Monitor computes it at that configuration; bad input
raises ValueError naming what is wrong."""

import json
import math
import re

import numpy as np
import pytest

import clearance
from conftest import DEFAULT_ROBOT, ROBOTS_DIR

pytestmark = pytest.mark.skipif(not clearance.viewer_available, reason="built without the viewer's script bundle")

SRDF = ROBOTS_DIR / "mobile_manipulator.srdf"


def scene_of(path):
    html = path.read_text(encoding="utf-8")
    match = re.search(r'<script id="clearance-scene" type="application/json">(.*?)</script>', html, re.S)
    assert match, "the page holds no scene"
    assert "http://" not in match.group(1) and "https://" not in match.group(1)
    return json.loads(match.group(1))


def test_robot_page_holds_every_element_and_the_monitors_pairs(tmp_path):
    out = tmp_path / "robot.html"
    assert clearance.view(str(DEFAULT_ROBOT), str(out), srdf=str(SRDF), samples=5) == str(out)
    scene = scene_of(out)
    model = clearance.load_urdf(str(DEFAULT_ROBOT), srdf=str(SRDF))
    elements = sum(len(model.collisions(link)) for link in range(model.num_links))
    assert scene["kind"] == "robot"
    assert scene["robot"]["num_elements"] == elements
    assert sum(len(link["elements"]) for link in scene["robot"]["links"]) == elements
    monitor = clearance.Monitor(model)
    # The configuration a slider's last value offers, for three sliders.
    for slider in scene["sliders"][:: max(1, len(scene["sliders"]) // 3)]:
        frame = scene["frames"][slider["frames"][-1]]
        q = np.array(frame["q"])
        assert q[slider["q_index"]] == slider["values"][-1]
        monitor.update(q)
        expected = monitor.closest_by_class()
        for name, pair in zip(scene["classes"], frame["pairs"]):
            if not expected[name].found:
                assert pair is None, name
                continue
            assert math.isclose(pair["d"], expected[name].distance, rel_tol=0, abs_tol=1e-12), (slider["joint"], name)
            assert np.allclose(pair["a"], expected[name].p_WA, atol=1e-12)


def test_robot_page_q_and_its_errors(tmp_path):
    model = clearance.load_urdf(str(DEFAULT_ROBOT))
    q = np.zeros(model.num_positions)
    q[model.position_index("left_joint_2")] = 0.5
    out = tmp_path / "q.html"
    clearance.view(str(DEFAULT_ROBOT), str(out), q=q)
    assert scene_of(out)["frames"][0]["q"] == pytest.approx(list(q), abs=0)
    with pytest.raises(ValueError, match=r"q: 2 values for robot 'mobile_manipulator' with \d+ movable joints"):
        clearance.view(str(DEFAULT_ROBOT), str(tmp_path / "bad.html"), q=[0.1, 0.2])
    with pytest.raises(ValueError, match="samples_per_joint: 1"):
        clearance.view(str(DEFAULT_ROBOT), str(tmp_path / "bad.html"), samples=1)


def test_run_directory_without_a_trajectory(tmp_path):
    with pytest.raises(ValueError, match="no trajectory.csv"):
        clearance.view(str(tmp_path), str(tmp_path / "scene.html"))
    assert not (tmp_path / "scene.html").exists()
