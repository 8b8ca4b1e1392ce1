"""Arm motion while walking (walk.arm_motion): the swing's phase, the free moment from a
wrench, the arms' differential inverse kinematics, the source system, refusals before
the run, and a short walk that waves."""

import copy
import dataclasses
import json

import numpy as np
import pytest
from hostile import FAST, HOSTILE, one_line_error, run_main, write
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from drake_walk import cli
from drake_walk.analysis.arm_metrics import free_moments, support_intervals, yaw_slips
from drake_walk.planning.arm_plan import arm_manipulability, play_arm_motion
from drake_walk.common.errors import InputError
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.arm_motion import (
    ArmMotionConfig,
    ArmSwingConfig,
    check_arm_motion_for_robot,
)
from drake_walk.config.scenario import load_scenario
from drake_walk.dance.arm_swing import foot_lead, swing_offsets
from drake_walk.dance.hand_ik import arm_rates, manipulability, pose_error
from drake_walk.planning.arm_plan import planned_arm_references
from drake_walk.planning.arm_swing_gain import matched_swing_gain, resolve_swing_gain
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.planning.multibody_plan import multibody_zmp_of_plan
from drake_walk.robots import load_robot_description, make_robot_plant, nominal_posture
from drake_walk.runs.preflight import check_runnable
from drake_walk.systems.sole_wrenches import wrench_about_cop

SCENARIOS = scenarios_dir()


# ----- pure math ----------------------------------------------------------------------


def test_a_hand_swings_against_the_opposite_foot():
    # The left foot 0.2 m ahead and moving forward at 0.5 m/s relative to the right,
    # walking along +y (yaw pi/2): the left hand goes back, the right one forward.
    lead, rate = foot_lead([0.0, 0.3, 0.0], [0.0, 0.1, 0.0], [0.0, 0.5, 0], [0, 0, 0],
                           np.pi / 2)
    assert_allclose([lead, rate], [0.2, 0.5], atol=1e-12)
    offsets, rates = swing_offsets(lead, rate, 0.5, [1.0, -1.0])
    assert_allclose(offsets, [-0.1, 0.1], atol=1e-12)
    assert_allclose(rates, [-0.25, 0.25], atol=1e-12)


def test_the_free_moment_is_the_z_torque_about_the_center_of_pressure():
    # 400 N on each of two corners 0.1 m either side of x = 0.2, plus a couple of
    # +-30 N along x at y = +-0.05: a free moment of 2 * 30 * 0.05 = 3 N m about z.
    points = np.array([[0.1, 0.05, 0.0], [0.3, -0.05, 0.0]])
    forces = np.array([[-30.0, 0.0, 400.0], [30.0, 0.0, 400.0]])
    wrench = wrench_about_cop(points, forces)
    assert_allclose(wrench[3:], [0.0, 0.0, 800.0], atol=1e-12)
    assert_allclose(wrench[:3], [0.0, 0.0, 3.0], atol=1e-12)
    # Moved anywhere on the ground, the same forces keep the same free moment.
    moved = wrench_about_cop(points + [1.0, -2.0, 0.0], forces)
    assert_allclose(moved, wrench, atol=1e-12)
    assert_allclose(wrench_about_cop(points, 0.001 * forces), np.zeros(6))  # unloaded


def test_the_support_soles_moment_and_turn_are_read_per_single_support():
    support = np.array([0, 1, 1, 0, 2, 2, 2, 0])
    wrenches = np.zeros((8, 12))
    wrenches[:, 2] = np.arange(8)  # the left sole's free moment
    wrenches[:, 8] = -np.arange(8)  # the right's
    moment = free_moments(wrenches, support)
    assert np.isnan(moment[[0, 3, 7]]).all()
    assert_allclose(moment[[1, 2, 4, 5, 6]], [1, 2, -4, -5, -6])
    wrenches[6, 5] = 50.0  # the left foot touches down early: no longer alone
    assert np.isnan(free_moments(wrenches, support)[6])
    assert support_intervals(support) == [(1, 3, 0), (4, 7, 1)]
    yaws = np.zeros((8, 2))
    yaws[:, 0] = [0, 0.01, 0.03, 0.5, 0.5, 0.5, 0.5, 0.5]  # the left turns 0.02 alone
    yaws[:, 1] = [0, 0, 0, 0, 0.1, 0.1, 0.13, 0.9]
    assert_allclose(yaw_slips(yaws, support), [0.02, 0.03], atol=1e-12)


def test_differential_ik_closes_a_pose_error_and_leaves_the_null_space_to_the_pull():
    rng = np.random.default_rng(3)
    J = rng.normal(size=(6, 7))
    error = rng.normal(size=6)
    q, q_nominal = np.zeros(7), rng.normal(size=7)
    qdot, damping = arm_rates(J, np.zeros(6), error, 2.0, q, q_nominal, 1.0)
    assert damping == 0.0
    assert_allclose(J @ qdot, 2.0 * error, atol=1e-10)  # the pull adds no task motion
    assert_allclose(pose_error(np.eye(3), [1, 2, 3], np.eye(3), [1, 2, 2.5]),
                    [0, 0, 0.5, 0, 0, 0], atol=1e-12)
    assert manipulability(np.eye(6)) == pytest.approx(1.0)
    assert manipulability(np.diag([1, 1, 1, 1, 1, 0.0])) == 0.0


# ----- the arms of the bundled robots ----------------------------------------------------


@pytest.mark.parametrize("robot", ["humanoid", "g1", "talos", "jvrc1"])
def test_every_bundled_arm_is_away_from_singularity_at_its_nominal_posture(robot):
    scenario = load_scenario(None, robot)
    _, model = make_robot_plant(scenario.robot_description())
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    for arm, figures in arm_manipulability(model, q0).items():
        assert figures["joints"] >= 6
        # The resolver damps below 1e-3: a hand task must not need it at the start.
        assert figures["smallest_singular_value"] > 0.02, (arm, figures)


def test_a_carried_hand_reaches_its_body_frame_pose_and_stays_there():
    scenario = load_scenario(f"{SCENARIOS}/carry.yaml", "humanoid")
    scenario.walk.steps = 1
    _, model = make_robot_plant(scenario.robot_description())
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    footsteps, plan = make_gait_plan(scenario)
    played = play_arm_motion(scenario, model, q0, footsteps, plan.duration)
    assert played["arms"] == [0, 1] and not any(played["swings"])
    error = np.linalg.norm(played["targets"] - played["reached"], axis=2)
    # Held in full between the ramps (0.6 s each, from 0.2 s and to the walk's end);
    # within them the feed-forward velocity keeps the lag to millimetres.
    held = (played["t"] > 0.8) & (played["t"] < plan.duration - 0.6)
    assert error[held].max() < 2e-4
    assert error.max() < 3e-3
    # The target: the nominal hand position plus the offset, in the body frame.
    start = played["reached"][0]
    middle = np.flatnonzero(held)[len(np.flatnonzero(held)) // 2]
    assert_allclose(played["targets"][middle] - start, [[0.1, 0, 0.05]] * 2, atol=1e-9)


# ----- refused before the run ----------------------------------------------------------


@pytest.mark.parametrize("text, says", [
    ("hands: [{arm: left_hand}]", ["walk.arm_motion.hands[0].arm = 'left_hand'",
                                   "left_arm, right_arm"]),
    ("hands: [{arm: left_arm, offset: [0.6, 0.0, 0.3]}]",
     ["walk.arm_motion.hands[0].offset = [0.6, 0.0, 0.3]", "cannot reach"]),
    ("waves: [{joint: elbow, amplitude: 3.0}]",
     ["walk.arm_motion.waves[0]", "'left_elbow'", "outside its limits"]),
    ("waves: [{joint: elbow, offset: -0.5, amplitude: 0.45, period: 0.1}]",
     ["walk.arm_motion.waves[0]", "beyond its limit of 8 rad/s"]),
    ("waves: [{joint: knee}]", ["walk.arm_motion.waves[0].joint = 'knee'",
                                "shoulder_pitch"]),
    ("swing: {gain: 5}", ["walk.arm_motion.swing.gain = 5", "[0, 2]"]),
    ("{swing: {gain: 0.5}, hands: [{arm: left_arm}]}", ["either swings or holds"]),
    ("hands: [{arm: left_arm, frame: hip}]", ["frame = 'hip'", "body, world"]),
    ("hands: [{arm: left_arm, frame: world}, {arm: right_arm, frame: world}]",
     ["hands[1].frame = 'world'", "one hand at most"]),
    ("{compensate: false, hands: [{arm: left_arm, frame: world}]}",
     ["compensate = False"]),
    ("{duration: 1.0, ramp_time: 0.8}", ["ramp_time = 0.8", "duration/2"]),
])
def test_an_arm_motion_the_robot_cannot_follow_is_one_line_and_writes_nothing(
        tmp_path, capfd, text, says):
    path = write(tmp_path, f"walk:\n  arm_motion: {text}\n" if text.startswith("{")
                 else f"walk:\n  arm_motion:\n    {text}\n")
    out = tmp_path / "out"
    code, _, err = run_main(["walk", "--robot", "humanoid", "--scenario", path,
                             "--steps", "2", "--no-replay", "--out", out], capfd)
    one_line_error(code, err, *says)
    assert not out.exists()


def test_an_arm_motion_on_a_robot_without_arms_is_refused():
    armless = dataclasses.replace(load_robot_description("humanoid"), arms=[],
                                  arm_joint_labels=[], dance=[])
    with pytest.raises(InputError, match=r"walk.arm_motion.swing: robot "
                                         r"'humanoid' has no arms"):
        check_arm_motion_for_robot(ArmMotionConfig(swing=ArmSwingConfig(gain=0.5)),
                                   armless)
    with pytest.raises(InputError, match="robot_dance"):
        check_arm_motion_for_robot(ArmMotionConfig(robot_dance=True), armless)
    check_arm_motion_for_robot(ArmMotionConfig(), armless)  # nothing moves: fine


# ----- a walk that waves ------------------------------------------------------------------


def test_a_short_walk_that_waves_keeps_its_feet_and_reports_the_free_moment(
        tmp_path, capfd):
    out = tmp_path / "out"
    code, line, err = run_main(["walk", "--robot", "humanoid", "--scenario",
                                f"{SCENARIOS}/walk_and_wave.yaml", "--steps", "1",
                                "--no-replay", "--out", out], capfd)
    assert code == 0, err
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["steps_completed"] == 1 and not metrics["fell"]
    log = np.load(out / "log.npz")
    arms = log["q"][:, log["arm_q_indices"]]
    assert np.ptp(arms, axis=0).max() > 0.5  # the shoulders dance (1 rad range)
    # The measured arms follow their references within servo lag.
    assert np.abs(arms - log["arm_positions_desired"]).max() < 0.05
    assert 0 < metrics["support_free_moment_peak_nm"] < 50
    assert max(metrics["zmp_rms_error_m"]) < 0.03


# ----- the plan: the arms' momentum and the matched swing ------------------------------


def _short_plan(name: str, steps: int, robot: str = "humanoid"):
    scenario = load_scenario(f"{SCENARIOS}/{name}.yaml", robot)
    scenario.walk.steps = steps
    _, model = make_robot_plant(scenario.robot_description())
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    footsteps, plan = make_gait_plan(scenario)
    return scenario, model, q0, footsteps, plan


def test_the_plans_multibody_zmp_moves_the_arms_as_the_walk_will():
    scenario, model, q0, footsteps, plan = _short_plan("walk_and_wave", 1)
    dt = scenario.control_period
    t = np.arange(int(np.floor(plan.duration / dt + 1e-9)) + 1) * dt
    references = planned_arm_references(scenario, model, q0, footsteps, t)
    still = copy.deepcopy(scenario)
    still.walk.arm_motion = ArmMotionConfig()
    assert planned_arm_references(still, model, q0, footsteps, t) is None
    _, held, _ = multibody_zmp_of_plan(scenario, footsteps, plan, model=model)
    _, waving, motion = multibody_zmp_of_plan(scenario, footsteps, plan, model=model,
                                              arm_references=references)
    arms = motion.q[:, model.arm_q_indices()]
    assert_allclose(arms, references[0], atol=0.02)  # the model's arms follow them
    # The dance's shoulders (1 rad at 2 s periods) move the multibody ZMP by
    # millimetres: the momentum the compensated plan now allows for.
    assert 0.002 < np.nanmax(np.abs(waving - held)) < 0.05


def test_the_matched_swing_gain_cancels_most_of_the_planned_free_moment():
    # Two steps: the first (a start step, from the feet side by side) swings a leg
    # half as far, and its yaw moment is mostly the body's.
    scenario, model, q0, footsteps, plan = _short_plan("arm_swing", 2)
    matched = matched_swing_gain(scenario, model, q0, footsteps, plan)
    assert 0.5 < matched["gain"] < 1.2  # 0.87 (0.84 over 10 steps)
    assert matched["planned_peak_swing_nm"] < 0.75 * matched["planned_peak_held_nm"]
    resolve_swing_gain(scenario, model, q0, footsteps, plan)
    assert scenario.walk.arm_motion.swing.gain == pytest.approx(matched["gain"])


@pytest.mark.slow
def test_arms_still_with_their_wrenches_logged_is_the_walk_without_arm_motion(tmp_path):
    figures = []
    for name, extra in (("plain", []), ("still", ["--scenario",
                                                  f"{SCENARIOS}/arms_still.yaml"])):
        out = tmp_path / name
        code = cli.main(["walk", "--robot", "humanoid", "--steps", "2", *extra,
                         "--no-replay", "--out", str(out)])
        assert code == 0
        metrics = json.loads((out / "metrics.json").read_text())
        figures.append((metrics["zmp_rms_error_m"], metrics["com_rms_error_m"]))
    assert figures[0] == figures[1]  # the same walk, to the last digit


@pytest.mark.slow
def test_a_world_frame_hand_keeps_its_pose_while_walking(tmp_path):
    out = tmp_path / "out"
    code = cli.main(["walk", "--robot", "talos", "--scenario",
                     f"{SCENARIOS}/world_hand.yaml", "--steps", "2", "--no-replay",
                     "--out", str(out)])
    assert code == 0
    task = json.loads((out / "metrics.json").read_text())["world_hand_task"]
    assert task["arm"] == "left_arm"
    assert task["position_rms_error_m"] < 0.004 and task["orientation_rms_error_rad"] < 0.01


ARM_FIELDS = ["start_time", "duration", "ramp_time", "swing.gain", "compensate",
              "robot_dance"]


@settings(FAST, max_examples=15)
@given(field=st.sampled_from(ARM_FIELDS), value=st.sampled_from(HOSTILE))
def test_a_hostile_arm_motion_value_is_accepted_or_named(tmp_path, field, value):
    """Property: any arm-motion field given any hostile value either loads and passes
    every check of a walk, or is refused in one line naming the field."""
    text = value
    for part in reversed(["walk", "arm_motion", *field.split(".")]):
        text = f"{{{part}: {text}}}"
    path = write(tmp_path, text + "\n")
    try:
        scenario = load_scenario(path, "humanoid")
        check_runnable(scenario, "walk", steps=1)
    except InputError as e:
        assert "\n" not in str(e)
        assert field.split(".")[-1] in str(e) or "walk.arm_motion" in str(e), str(e)
