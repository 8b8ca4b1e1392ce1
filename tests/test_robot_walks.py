"""The bundled robots walk and dance, closed loop in Drake.

A short walk of the G1 (2 steps) runs in CI; the 10-step walks, the turning walks, the
dances and the hand pose task of every new robot are slow. Each robot walks with its
own default gait and servos and the paper's controller gains; figures are measured on
the true state and the contact forces (metrics.json).
"""

import pytest

from drake_walk.runs.dance import run_dance
from drake_walk.runs.walk import run_walk
from drake_walk.robots import load_robot_description
from drake_walk.config.scenario import default_scenario, load_scenario

NEW_ROBOTS = ("g1", "talos", "jvrc1")
HAND_TASK_DANCE = "models/talos/hand_task_dance.yaml"


def _assert_walk_targets(metrics, robot, steps):
    sole_length = min(leg.sole.length for leg in load_robot_description(robot).legs)
    assert not metrics["fell"]
    assert not metrics["non_sole_ground_contact"]
    assert metrics["steps_completed"] == steps
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    assert max(metrics["zmp_rms_error_m"]) <= 0.10 * sole_length
    assert max(metrics["com_rms_error_m"]) <= 0.01
    assert metrics["distance_travelled_m"] == pytest.approx(
        metrics["distance_planned_m"], rel=0.05)
    assert metrics["servo_peak_torque_over_limit_max"] < 1.0  # never at the limit


def test_a_short_walk_of_the_g1(tmp_path):
    """CI: two steps of the G1 (a real model: converted meshes, corner-sphere soles,
    7-DOF arms, a held waist), every footstep landed, nothing but the soles touching."""
    metrics = run_walk(default_scenario("g1"), tmp_path / "walk", steps=2, replay=False)
    assert metrics["robot"] == "g1"
    assert not metrics["fell"] and not metrics["non_sole_ground_contact"]
    assert metrics["steps_completed"] == 2
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    assert max(metrics["com_rms_error_m"]) <= 0.01
    assert metrics["distance_travelled_m"] == pytest.approx(
        metrics["distance_planned_m"], rel=0.05)
    assert metrics["servo_peak_torque_over_limit_max"] < 1.0


@pytest.mark.slow
@pytest.mark.parametrize("robot", NEW_ROBOTS)
def test_ten_steps_meet_the_targets(tmp_path, robot):
    metrics = run_walk(default_scenario(robot), tmp_path / "walk", steps=10,
                       replay=False)
    _assert_walk_targets(metrics, robot, 10)


@pytest.mark.slow
@pytest.mark.parametrize("robot", NEW_ROBOTS)
def test_a_turning_walk_meets_the_targets(tmp_path, robot):
    scenario_file = tmp_path / "turn.yaml"
    scenario_file.write_text("walk: {yaw_per_step: 0.1}\n")
    metrics = run_walk(load_scenario(scenario_file, robot=robot), tmp_path / "walk",
                       steps=10, replay=False)
    _assert_walk_targets(metrics, robot, 10)


@pytest.mark.slow
@pytest.mark.parametrize("robot", NEW_ROBOTS)
def test_the_dance_keeps_the_com_and_compensation_is_what_keeps_it(tmp_path, robot):
    scenario = default_scenario(robot)
    with_compensation = run_dance(scenario, tmp_path / "dance", replay=False)
    without = run_dance(scenario, tmp_path / "free", compensate=False, replay=False)
    deviation = with_compensation["com_max_horizontal_deviation_m"]
    assert deviation <= 0.002
    assert without["com_max_horizontal_deviation_m"] >= 10 * deviation
    assert with_compensation["servo_peak_torque_over_limit_max"] < 1.0


@pytest.mark.slow
def test_a_hand_pose_task_on_a_7_dof_arm(tmp_path):
    """Talos's left hand draws a 12 cm circle, orientation held; its hand (true state)
    stays within 5 mm of the task while the CoM is kept."""
    from drake_walk.common.paths import models_dir

    scenario = load_scenario(models_dir().parent / HAND_TASK_DANCE, robot="talos")
    metrics = run_dance(scenario, tmp_path / "dance", replay=False)
    assert metrics["hand_travel_m"] == pytest.approx(0.12)
    assert metrics["hand_position_error_max_m"] <= 0.005
    assert metrics["com_max_horizontal_deviation_m"] <= 0.002
    assert metrics["servo_peak_torque_over_limit_max"] < 1.0
