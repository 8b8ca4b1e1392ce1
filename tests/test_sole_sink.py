"""Sole-sink compensation: the soles commanded as low as the compliant ground
lets them sink, the desired ZMP logged at each plant step's start, and what both do to
a walk's touchdowns and ZMP error.

The walks are short (3 steps, about 6 simulated s each) and run in CI.
"""

import copy

import numpy as np
import pytest
from resolver_rig import resolver_rig
from touchdowns import touchdown_lags

from drake_walk.analysis.report import load_log
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.builders.walk import scenario_sole_sink
from drake_walk.runs.walk import run_walk
from drake_walk.robots import make_robot_plant
from drake_walk.config.scenario import Scenario

SINK = 1e-3  # [m], larger than any real one so the offsets stand out


def _resolver_rig(sole_sink):
    resolver, run, planned, left, right = resolver_rig(sole_sink=sole_sink)

    def soles_z(support, zmp, ticks=200):
        return np.array([pose.translation()[2] for pose in run(support, zmp, ticks)])

    return resolver, soles_z, left, right, np.array([p.translation()[2] for p in planned])


def test_each_sole_is_commanded_its_share_of_the_sink_below_its_plan():
    resolver, soles_z, left, right, planned_z = _resolver_rig(SINK)
    assert resolver.HasInputPort("zmp_desired")
    # Left single support: the left sole carries everything, the right nothing.
    z = soles_z(support=1, zmp=left)
    np.testing.assert_allclose(z - planned_z, [-SINK, 0.0], atol=1e-6)
    # Double support with the ZMP three quarters of the way to the left sole.
    z = soles_z(support=0, zmp=right + 0.75 * (left - right))
    np.testing.assert_allclose(z - planned_z, [-0.75 * SINK, -0.25 * SINK], atol=1e-6)


def test_without_a_sink_the_soles_are_commanded_where_planned():
    resolver, soles_z, left, _, planned_z = _resolver_rig(0.0)
    assert not resolver.HasInputPort("zmp_desired")
    np.testing.assert_allclose(soles_z(support=1, zmp=left), planned_z, atol=1e-9)


def _walk(tmp_path, name, sole_sink_compensation):
    scenario = Scenario()
    scenario.robot.sole_sink_compensation = sole_sink_compensation
    out = tmp_path / name
    metrics = run_walk(scenario, out, steps=3, replay=False)
    return scenario, load_log(out), metrics


def _stance_depth_and_touchdown_lag(log, robot):
    """The loaded stance sole's mean depth in single support [m], and the time [s] from
    each planned touchdown to the swing sole's first 20 N (negative: early)."""
    plant, model = robot
    context = plant.CreateDefaultContext()
    q = log["q"]
    support = np.round(log["support"][:, 0]).astype(int)
    depths = []
    for i in np.flatnonzero(support > 0)[::5]:
        plant.SetPositions(context, q[i])
        stance = model.sole_frames()[support[i] - 1]
        depths.append(-stance.CalcPoseInWorld(context).translation()[2])
    return float(np.mean(depths)), touchdown_lags(log)


@pytest.fixture(scope="module")
def walks(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sink")
    return {on: _walk(tmp, f"sink_{on}", on) for on in (False, True)}


def test_the_measured_sink_is_the_stance_soles_depth(walks):
    scenario, log, _ = walks[True]
    robot = make_robot_plant(scenario.robot_description())
    sink = scenario_sole_sink(scenario)
    assert 1e-4 < sink < 3e-3
    depth, _ = _stance_depth_and_touchdown_lag(log, robot)
    # The standing measure misses the stance leg's own servo sag (about 0.04 mm here).
    assert depth == pytest.approx(sink, abs=1e-4)


def test_with_the_sink_compensated_the_swing_foot_lands_when_planned(walks):
    scenario, _, _ = walks[True]
    robot = make_robot_plant(scenario.robot_description())
    _, lags_off = _stance_depth_and_touchdown_lag(walks[False][1], robot)
    _, lags_on = _stance_depth_and_touchdown_lag(walks[True][1], robot)
    assert np.all(lags_off <= -0.03)  # the rigid model lands its swing foot early
    assert np.all(np.abs(lags_on) <= 0.015)  # one or two log periods
    for on in (False, True):
        assert walks[on][2]["steps_completed"] == 3 and not walks[on][2]["fell"]


def test_the_step_start_desired_zmp_is_the_plan_one_plant_step_earlier(walks):
    scenario, log, metrics = walks[False]
    scenario = copy.deepcopy(scenario)
    scenario.walk.steps = 3
    _, plan = make_gait_plan(scenario)
    t = log["t"][1:]
    np.testing.assert_allclose(log["zmp_desired_step_start"][1:],
                               plan.zmp(t - scenario.plant.time_step), atol=1e-12)
    aligned = np.asarray(metrics["zmp_rms_error_step_aligned_m"])
    same_instant = np.asarray(metrics["zmp_rms_error_m"])
    # At each support change the same-instant comparison counts a whole log period of
    # the ZMP's jump; the aligned one only what the contact forces really lag.
    assert np.all(aligned < same_instant)
    # A robot reproducing the desired ZMP one plant step late scores the floor.
    floor = np.sqrt(np.mean(
        (log["zmp_desired"][1:] - log["zmp_desired_step_start"][1:]) ** 2, axis=0))
    np.testing.assert_allclose(metrics["zmp_rms_error_same_instant_floor_m"], floor)
    assert np.all(floor > 0.003)  # the plan's ZMP jumps 3-13 cm at each support change


def test_a_steered_walk_refuses_the_plan_compensation(tmp_path):
    from drake_walk.common.errors import InputError
    from drake_walk.config.scenario import load_scenario

    path = tmp_path / "steered.yaml"
    path.write_text("walk:\n  commands:\n    - {time: 1.0, forward: 0.2}\n"
                    "planner: {multibody_compensation: true}\n"
                    "robot: {sole_sink_compensation: true}\n")
    with pytest.raises(InputError, match="planner.multibody_compensation = True"):
        load_scenario(path)
    path.write_text("walk:\n  commands:\n    - {time: 1.0, forward: 0.2}\n"
                    "robot: {sole_sink_compensation: true}\n")
    assert load_scenario(path).robot.sole_sink_compensation


@pytest.mark.slow
def test_both_compensations_meet_the_step_aligned_zmp_target_on_the_humanoid(tmp_path):
    """The compensations on the default robot, 10 steps: with the plan compensated and the sole
    sink compensated, step-aligned ZMP RMS <= 0.8 cm per axis and the CoM not worse."""
    runs = {}
    for both in (False, True):
        scenario = Scenario()
        scenario.planner.multibody_compensation = both
        scenario.robot.sole_sink_compensation = both
        runs[both] = run_walk(scenario, tmp_path / f"both_{both}", replay=False)
    assert runs[True]["steps_completed"] == 10 and not runs[True]["fell"]
    aligned = np.asarray(runs[True]["zmp_rms_error_step_aligned_m"])
    assert np.all(aligned <= 0.008)  # measured 0.66, 0.66 cm
    assert np.all(aligned < np.asarray(runs[False]["zmp_rms_error_step_aligned_m"]))
    assert np.all(np.asarray(runs[True]["com_rms_error_m"])
                  <= np.asarray(runs[False]["com_rms_error_m"]))
