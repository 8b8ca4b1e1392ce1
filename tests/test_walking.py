"""Closed-loop walking in contact simulation (issue: Sec. V, Fig. 4 and Fig. 7).

Outcomes are measured from the plant's true state and the contact forces. A short walk
runs in CI; the issue's 10-step targets, the 30-step walk and the push are slow.
"""

import copy
import json

import numpy as np
import pytest

from drake_walk.analysis.report import load_log
from drake_walk.runs.report import report_folder
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.runs.walk import run_walk
from drake_walk.config.scenario import Scenario
from drake_walk.builders.stepping import find_system, system_names

LOG_KEYS = ("t", "q", "v", "position_names", "com_desired", "com_measured",
            "zmp_desired", "zmp_measured", "support")
METRIC_KEYS = ("model_file", "steps_planned", "steps_completed", "fell",
               "zmp_rms_error_m", "com_rms_error_m", "zmp_inside_support_fraction",
               "distance_planned_m", "distance_travelled_m", "sim_time_s", "wall_time_s",
               "real_time_factor", "scenario")


@pytest.fixture(scope="module")
def short_walk(tmp_path_factory):
    """Four steps with the paper's gait and gains, in full contact simulation."""
    out = tmp_path_factory.mktemp("walk") / "run"
    metrics = run_walk(Scenario(), out, steps=4, replay=False)
    return out, metrics


def test_short_walk_writes_its_log_metrics_plots_and_graph(short_walk):
    out, metrics = short_walk
    log = load_log(out)
    for key in LOG_KEYS:
        assert key in log, key
    n = len(log["t"])
    assert log["q"].shape == (n, len(log["position_names"]))
    assert log["com_measured"].shape == (n, 3) and log["zmp_measured"].shape == (n, 2)
    assert set(np.unique(np.round(log["support"]))) == {0.0, 1.0, 2.0}
    on_disk = json.loads((out / "metrics.json").read_text())
    for key in METRIC_KEYS:
        assert key in on_disk, key
    assert on_disk["model_file"] == "models/humanoid/humanoid.urdf"
    for name in ("com_zmp.png", "top_view.png", "diagram.dot"):
        assert (out / name).stat().st_size > 0


def test_short_walk_reaches_its_footsteps_without_falling(short_walk):
    _, metrics = short_walk
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"] == 4
    assert metrics["body_center_max_height_deviation_m"] < 0.05
    assert not metrics["non_sole_ground_contact"]
    # 4 steps of 2B = 0.2 m (the first and last are half steps): 0.5 m of CoM travel.
    assert metrics["distance_planned_m"] == pytest.approx(0.5, abs=1e-6)
    assert metrics["distance_travelled_m"] == pytest.approx(0.5, rel=0.05)


def test_short_walk_tracks_the_plan(short_walk):
    """The tracking targets, on the short walk (figures in the README)."""
    _, metrics = short_walk
    assert max(metrics["com_rms_error_m"]) < 0.01
    assert max(metrics["zmp_rms_error_m"]) < 0.02
    assert metrics["zmp_inside_support_fraction"] >= 0.99


def test_short_walk_servo_torques_are_logged_against_the_effort_limits(short_walk):
    out, metrics = short_walk
    with np.load(out / "log.npz") as log:
        torque, limits = np.abs(log["actuation"]), log["effort_limits"]
        names = [str(name) for name in log["actuator_names"]]
    assert torque.shape[1] == len(limits) == len(names) == 24
    assert np.all(limits > 0)
    ratios = metrics["servo_peak_torque_over_limit"]
    assert list(ratios) == names
    for k, name in enumerate(names):
        assert ratios[name] == pytest.approx(torque[:, k].max() / limits[k])
    # The legs carry the robot: their torques are well above the arms', and no servo
    # reaches its limit on this walk.
    assert metrics["servo_peak_torque_over_limit_max"] == max(ratios.values()) < 1.0
    assert "knee" in metrics["servo_peak_torque_over_limit_joint"]
    assert metrics["servo_saturated_fraction"] == 0.0


def test_report_recomputes_the_walk_metrics(short_walk, tmp_path):
    import shutil
    out, metrics = short_walk
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "metrics.json").unlink()
    (copy / "com_zmp.png").unlink()
    recomputed = report_folder(copy)
    for key in ("steps_completed", "fell", "zmp_rms_error_m", "com_rms_error_m",
                "zmp_inside_support_fraction", "distance_travelled_m"):
        assert recomputed[key] == metrics[key], key
    assert (copy / "com_zmp.png").is_file()


def test_the_walk_diagram_is_the_papers_fig_4():
    diagram = build_walk_diagram(Scenario(), steps=2).diagram
    names = system_names(diagram)
    for name in ("zmp_planner", "com_planner", "walking_controller", "kinematic_resolver",
                 "plant", "zmp_estimator", "com_estimator"):
        assert name in names, name


def test_a_fall_is_detected(tmp_path):
    """With the servos nearly limp the robot falls, and the metrics say so."""
    scenario = Scenario()
    scenario.robot.servos = copy.deepcopy(scenario.servo_gains())  # the robot's, limp
    scenario.robot.servos.leg_kp = 50.0
    scenario.robot.servos.leg_kd = 1.0
    scenario.robot.servo_feedforward = False
    metrics = run_walk(scenario, tmp_path / "fall", steps=2, replay=False)
    assert metrics["fell"]
    assert metrics["steps_completed"] < 2


# The 10-step walk with feedback is the main target and takes ~7 s: it runs in
# CI. The feed-forward-only baseline is slow.
@pytest.mark.parametrize("feedforward_only", [
    False, pytest.param(True, marks=pytest.mark.slow)])
def test_ten_steps_meet_the_targets(tmp_path, feedforward_only):
    metrics = run_walk(Scenario(), tmp_path / "walk", steps=10,
                       feedforward_only=feedforward_only, replay=False)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == 10
    assert metrics["body_center_max_height_deviation_m"] < 0.05
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    assert max(metrics["com_rms_error_m"]) <= 0.01
    assert metrics["distance_travelled_m"] == pytest.approx(
        metrics["distance_planned_m"], rel=0.05)
    if not feedforward_only:
        assert max(metrics["zmp_rms_error_m"]) <= 0.02


@pytest.mark.slow
def test_thirty_steps(tmp_path):
    metrics = run_walk(Scenario(), tmp_path / "walk", steps=30, replay=False)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == 30
    assert metrics["distance_travelled_m"] == pytest.approx(
        metrics["distance_planned_m"], rel=0.05)


def test_support_polygon_of_the_loaded_soles():
    from drake_walk.analysis.walk_metrics import (
        convex_hull,
        inside_polygon,
        zmp_inside_support_polygon,
    )
    from drake_walk.robots import SoleSize
    square = convex_hull(np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]]))
    assert len(square) == 4
    assert inside_polygon(np.array([0.5, 0.5]), square)
    assert not inside_polygon(np.array([1.5, 0.5]), square)
    left, right = np.array([[0.0, 0.09, 0.0]]), np.array([[0.0, -0.09, 0.0]])
    between = np.array([[0.0, 0.0]])  # between the soles: only in the two-foot polygon
    soles = (SoleSize(0.22, 0.12), SoleSize(0.22, 0.12))
    both = zmp_inside_support_polygon(between, left, right, np.array([[True, True]]),
                                      soles)
    one = zmp_inside_support_polygon(between, left, right, np.array([[True, False]]),
                                     soles)
    assert both[0] and not one[0]


@pytest.mark.slow
def test_a_lateral_push_mid_walk_is_survived_with_feedback(tmp_path):
    """200 N for 0.1 s on the pelvis, at 5 s (left single support), along +y: survived
    with the paper's feedback; the feed-forward-only walk falls (README figures)."""
    scenario = Scenario()
    scenario.walk.push.force = 200.0
    with_feedback = run_walk(scenario, tmp_path / "feedback", steps=10, replay=False)
    assert not with_feedback["fell"]
    assert with_feedback["steps_completed"] == 10
    without = run_walk(scenario, tmp_path / "feedforward", steps=10,
                       feedforward_only=True, replay=False)
    assert without["fell"]


def test_servo_command_hold_follows_the_resolver_within_a_plant_step():
    """The C++ first-order hold of the joint commands equals the resolver's own
    integration up to one plant step of joint motion."""
    from pydrake.systems.analysis import Simulator
    walk = build_walk_diagram(Scenario(), steps=2)
    diagram, plant = walk.diagram, walk.plant
    resolver = find_system(diagram, "kinematic_resolver")
    command = find_system(diagram, "servo_position_command")
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), walk.initial_q)
    h = plant.time_step()
    worst = 0.0
    for t in np.arange(1.6, 2.2, 0.0137):  # inside the first swing, off the ticks
        simulator.AdvanceTo(t)
        held = command.get_output_port().Eval(command.GetMyContextFromRoot(context))
        servo = resolver.GetOutputPort("servo_state_desired").Eval(
            resolver.GetMyContextFromRoot(context))
        velocity = resolver.GetOutputPort("servo_velocity_desired").Eval(
            resolver.GetMyContextFromRoot(context))
        np.testing.assert_array_equal(velocity, servo[24:])
        gap = np.abs(held - servo[:24]).max()
        assert gap <= 2 * h * np.abs(velocity).max() + 1e-9
        worst = max(worst, gap)
    assert worst > 0.0  # the two are computed independently
