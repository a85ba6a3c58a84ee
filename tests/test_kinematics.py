import numpy as np
import pinocchio as pin
import pytest

from bt_vla.errors import RobotConfigError
from bt_vla.grasp import grasp_candidates, top_down_rotation
from bt_vla.kinematics import IKSolver
from bt_vla.robot import load_arm, load_robot, load_robot_config


@pytest.fixture(scope="module")
def panda():
    return load_arm("panda")


def test_panda_model_from_example_robot_data(panda):
    assert panda.nq == 7
    assert panda.config.end_effector == "panda_hand_tcp"
    assert panda.within_limits(panda.q_home)
    np.testing.assert_allclose(panda.q_home[:4], [0.0, -0.785398, 0.0, -2.35619], atol=1e-6)


def test_ik_reaches_a_top_grasp_within_limits(panda):
    solver = IKSolver(panda)
    target = pin.SE3(top_down_rotation(np.array([0.0, -1.0, 0.0])), np.array([0.45, 0.10, 0.07]))
    result = solver.solve(target, panda.q_home)
    assert result.success and result.error < 1e-6
    assert panda.within_limits(result.q)
    reached = panda.ee_pose(result.q)
    np.testing.assert_allclose(reached.translation, target.translation, atol=1e-6)
    np.testing.assert_allclose(reached.rotation, target.rotation, atol=1e-5)


def test_ik_reports_unreachable_with_residual(panda):
    solver = IKSolver(panda, restarts=2)
    result = solver.solve(pin.SE3(np.eye(3), np.array([1.5, 0.0, 0.05])), panda.q_home)
    assert not result.success and result.position_error > 0.3
    assert panda.within_limits(result.q)


def test_ik_is_deterministic(panda):
    solver = IKSolver(panda)
    target = pin.SE3(top_down_rotation(np.array([1.0, 0.0, 0.0])), np.array([0.3, -0.3, 0.15]))
    a, b = solver.solve(target, panda.q_home), solver.solve(target, panda.q_home)
    np.testing.assert_array_equal(a.q, b.q)


def test_robot_base_offset_moves_targets(panda):
    moved = panda.with_base(pin.SE3(np.eye(3), np.array([0.2, 0.0, 0.0])))
    np.testing.assert_allclose(
        moved.ee_pose(panda.q_home).translation - panda.ee_pose(panda.q_home).translation,
        [0.2, 0.0, 0.0],
        atol=1e-12,
    )


def test_grasp_candidates_respect_gripper_opening(kitchen, rules):
    cup = kitchen.get("red_cup")
    candidates = grasp_candidates(cup, rules.motion, 0.08, 0.005)
    by_name = {c.name: c for c in candidates}
    assert all(by_name[n].fits for n in ("top_y", "top_y_flipped", "top_x", "top_x_flipped"))
    # 45 degrees across a box is its diagonal: 0.07 x 0.07 -> 0.099 m, wider than the hand opens
    assert by_name["top_r45"].width == pytest.approx(cup.size[0] * 2**0.5) and not by_name["top_r45"].fits
    top = candidates[0]
    assert top.grasp.translation[2] == pytest.approx(cup.top - rules.motion.finger_depth_m)
    assert top.pre_grasp.translation[2] == pytest.approx(top.grasp.translation[2] + rules.motion.approach_m)
    np.testing.assert_allclose(top.grasp.rotation[:, 2], [0, 0, -1])
    wide = cup.moved_to(cup.position)
    object.__setattr__(wide, "size", (0.12, 0.10, 0.1))
    assert not any(c.fits for c in grasp_candidates(wide, rules.motion, 0.08, 0.005))


def test_unknown_robot_is_a_clear_error():
    with pytest.raises(RobotConfigError, match=r"robot .r2d2. not found .*bundled robots: panda"):
        load_robot_config("r2d2")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("reach_m: 0.95 ", "reach_m: .nan "), "reach_m: must be a positive number"),
        (("shoulder: [0.0, 0.0, 0.333]", "shoulder: [0, 0]"), "shoulder: must be 3 finite numbers"),
        (("home: default", "home: [9, 9, 9, 9, 9, 9, 9]"), "is outside the joint limits"),
        (("max_opening_m: 0.08", "max_opening_m: -0.08"), "max_opening_m: must be a positive number"),
        (("urdf: panda_description/urdf/panda.urdf", "urdf: panda_description/srdf/panda.srdf"), "not a URDF"),
    ],
)
def test_bad_robot_configs_are_refused(tmp_path, edit, message):
    from .conftest import ROOT

    text = (ROOT / "robots" / "panda.yaml").read_text()
    assert edit[0] in text
    path = tmp_path / "bad_panda.yaml"
    path.write_text(text.replace(edit[0], edit[1]))
    with pytest.raises(RobotConfigError, match=message):
        load_robot(str(path))
