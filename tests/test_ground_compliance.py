"""The stance sole's tilt read from the IMU and the foot force difference control
their plain math, the estimator and resolver that use them, and what they do
to G1's touchdowns (its 5 cm wide sole rolls on the compliant ground).

The walks in CI are short (3 steps); the 10-step targets on every bundled robot are
`slow`.
"""

import numpy as np
import pytest
from humanoid_model import make_humanoid_plant, nominal_posture
from resolver_rig import COM_HEIGHT, DT, resolver_rig
from touchdowns import touchdown_lags
from numpy.testing import assert_allclose
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_walk.analysis.report import load_log
from drake_walk.runs.walk import run_walk
from drake_walk.control.foot_force_difference import (
    HEIGHT_DIFFERENCE_LIMIT,
    height_difference_update,
)
from drake_walk.common.errors import InputError
from drake_walk.kinematics.sole_tilt import (
    composed_tilt,
    held_tilt,
    relative_tilt,
    rotation_from_vector,
    target_for_tilted_base,
    tilt_vector,
)
from drake_walk.common.paths import scenarios_dir
from drake_walk.robots import bundled_robots
from drake_walk.config.scenario import Scenario, default_scenario, load_scenario
from drake_walk.systems import ComEstimator

TILT = np.array([0.004, -0.003, 0.0])  # [rad], roll and pitch as G1's soles show
FORCE_GAIN = 5e-5  # [m/(N s)], compensated.yaml's and docs/design/compensations.md's


# ----- plain math --------------------------------------------------------------------

def test_rotation_from_vector_is_drakes_angle_axis():
    theta = np.array([0.3, -0.2, 0.5])
    angle = np.linalg.norm(theta)
    expected = RotationMatrix(AngleAxis(angle, theta / angle)).matrix()
    assert_allclose(rotation_from_vector(theta), expected, atol=1e-14)
    assert_allclose(rotation_from_vector(np.zeros(3)), np.eye(3))


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5])
def test_tilt_vector_recovers_a_roll_and_pitch_whatever_the_yaw(yaw):
    R_anchor = RollPitchYaw(0, 0, yaw).ToRotationMatrix().matrix()
    R_real = rotation_from_vector(TILT) @ R_anchor
    assert_allclose(tilt_vector(R_anchor, R_real[2, :]), TILT, atol=1e-12)
    # A yaw error of the measured sole (an IMU's drift) changes nothing: only the
    # world's up in the sole frame is read.
    R_drifted = RollPitchYaw(0, 0, 0.3).ToRotationMatrix().matrix() @ R_real
    assert_allclose(tilt_vector(R_anchor, R_drifted[2, :]), TILT, atol=1e-12)
    assert_allclose(tilt_vector(R_anchor, R_anchor[2, :]), np.zeros(3), atol=1e-15)


def test_the_target_for_a_tilted_base_lands_the_real_limb_on_the_plan():
    X_desired = RigidTransform(RollPitchYaw(0.0, 0.0, 0.2), [0.3, 0.16, 0.0])
    pivot = np.array([0.1, -0.08, -0.001])
    X_model = target_for_tilted_base(X_desired.GetAsMatrix34(), TILT, pivot)
    # The real robot is the model turned by the tilt about the pivot.
    R = rotation_from_vector(TILT)
    assert_allclose(R @ X_model[:, :3], X_desired.rotation().matrix(), atol=1e-14)
    assert_allclose(pivot + R @ (X_model[:, 3] - pivot), X_desired.translation(),
                    atol=1e-14)
    # Rolling the stance sole by 4 mrad moves a foot 0.24 m to its side by about 1 mm:
    # what the model must make up for.
    assert abs(X_model[2, 3] - X_desired.translation()[2]) > 5e-4


def test_the_held_tilt_shrinks_with_the_base_soles_load():
    assert_allclose(held_tilt(TILT, 0.6, 0.6), TILT)
    assert_allclose(held_tilt(TILT, 0.3, 0.6), 0.5 * TILT)
    assert_allclose(held_tilt(TILT, 0.0, 0.6), np.zeros(3))
    assert_allclose(held_tilt(TILT, 0.9, 0.6), TILT)  # never beyond the touchdown tilt
    assert_allclose(held_tilt(TILT, 0.5, 0.0), np.zeros(3))


@pytest.mark.parametrize("robot", sorted(bundled_robots()))
def test_the_compensated_scenario_turns_every_compensation_on(robot):
    scenario = load_scenario(scenarios_dir() / "compensated.yaml", robot=robot)
    scenario.validate()
    assert scenario.robot.description == robot
    assert scenario.gait == default_scenario(robot).gait  # the robot's own gait
    assert scenario.planner.multibody_compensation
    assert scenario.robot.sole_sink_compensation and scenario.robot.sole_tilt_compensation
    assert scenario.controller.foot_force_difference_gain == FORCE_GAIN
    # Off by default (docs/design/compensations.md says why).
    defaults = default_scenario(robot)
    assert not (defaults.planner.multibody_compensation
                or defaults.robot.sole_sink_compensation
                or defaults.robot.sole_tilt_compensation)
    assert defaults.controller.foot_force_difference_gain == 0.0


def test_the_force_difference_law():
    kw = dict(gain=FORCE_GAIN, time_constant=0.1, dt=DT)
    # Forces as planned: nothing to do; a height difference leaks away with T.
    assert height_difference_update(0.0, 0.75, 300.0, 100.0, **kw) == 0.0
    assert height_difference_update(1e-3, 0.75, 300.0, 100.0, **kw) == pytest.approx(
        1e-3 * (1 - DT / 0.1))
    # The left sole carries 50 N more than its share: it is raised (z > 0).
    z = height_difference_update(0.0, 0.5, 250.0, 150.0, **kw)
    assert z == pytest.approx(DT * FORCE_GAIN * 100.0)
    # Left single support, the right (swing) foot touching early with 40 N: the right
    # foot is raised (z < 0) although the left carries all the rest.
    assert height_difference_update(0.0, 1.0, 280.0, 40.0, **kw) == pytest.approx(
        -DT * FORCE_GAIN * 80.0)
    assert height_difference_update(0.0, 0.5, 1e6, 0.0, **kw) == HEIGHT_DIFFERENCE_LIMIT
    assert height_difference_update(0.0, 0.5, 0.0, 1e6, **kw) == -HEIGHT_DIFFERENCE_LIMIT


def test_the_scenario_checks_the_force_control_settings():
    scenario = Scenario()
    scenario.controller.foot_force_difference_gain = -1e-4
    with pytest.raises(InputError, match=r"foot_force_difference_gain = -0.0001: must"):
        scenario.validate()
    scenario.controller.foot_force_difference_gain = 1e-4
    scenario.controller.foot_force_difference_time_constant = 0.0
    with pytest.raises(InputError, match=r"foot_force_difference_time_constant = 0.0"):
        scenario.validate()


# ----- the estimator -----------------------------------------------------------------

@pytest.mark.parametrize("estimator_class", [ComEstimator])
def test_the_imu_tilt_puts_the_com_estimate_on_the_true_com(estimator_class):
    plant, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid, COM_HEIGHT)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    anchor = humanoid.sole_frames()[1].CalcPoseInWorld(context)
    # The real robot: the whole posture rolled and pitched about the anchored sole.
    R = RotationMatrix(rotation_from_vector(TILT))
    p = anchor.translation()
    X_tilt = RigidTransform(R, p - R.matrix() @ p)
    body = humanoid.body_center()
    plant.SetFreeBodyPose(context, body, X_tilt @ plant.EvalBodyPoseInWorld(context, body))
    true_com = plant.CalcCenterOfMassPositionInWorld(context)
    state = np.concatenate([plant.GetPositions(context), np.zeros(plant.num_velocities())])
    estimates = {}
    for sole_tilt in (False, True):
        estimator = estimator_class(humanoid, plant.num_positions(),
                                    plant.num_velocities(), sole_tilt=sole_tilt)
        est_context = estimator.CreateDefaultContext()
        estimator.GetInputPort("plant_state").FixValue(est_context, state)
        estimator.GetInputPort("base_limb").FixValue(est_context, [1.0])
        estimator.GetInputPort("base_sole_pose").FixValue(
            est_context, AbstractValue.Make(anchor))
        estimates[sole_tilt] = estimator.GetOutputPort("com_measured").Eval(est_context)
        assert estimator.HasOutputPort("base_sole_tilt") == sole_tilt
        if sole_tilt:
            assert_allclose(estimator.GetOutputPort("base_sole_tilt").Eval(est_context),
                            TILT, atol=1e-12)
    assert_allclose(estimates[True], true_com, atol=1e-9)
    # Encoders alone miss the tilt by about tilt x CoM height (3.4 mm here).
    assert np.linalg.norm(estimates[False] - true_com) > 2.5e-3


# ----- the resolver ------------------------------------------------------------------

def test_the_swing_target_allows_for_the_measured_tilt_of_the_base_sole():
    resolver, run, planned, left, right = resolver_rig(sole_tilt=True)
    assert resolver.HasInputPort("base_sole_tilt")
    assert not resolver.HasInputPort("foot_normal_forces")
    # Right single support (base: the right sole, anchored where planned).
    soles = run(support=2, zmp=right, tilt=TILT)
    expected = target_for_tilted_base(planned[0].GetAsMatrix34(), TILT,
                                      planned[1].translation())
    assert_allclose(soles[0].translation(), expected[:, 3], atol=1e-6)
    assert_allclose(soles[1].translation(), planned[1].translation(), atol=1e-9)
    # Double support, the ZMP moved to 3/4 of the right sole's load, then to 1/4: the
    # tilt held from touchdown (3/4 then) shrinks to a third with the right's share.
    soles = run(support=0, zmp=right + 0.25 * (left - right), tilt=-TILT)
    expected = target_for_tilted_base(planned[0].GetAsMatrix34(), TILT,
                                      planned[1].translation())
    assert_allclose(soles[0].translation(), expected[:, 3], atol=1e-6)
    soles = run(support=0, zmp=right + 0.75 * (left - right), tilt=-TILT)
    expected = target_for_tilted_base(planned[0].GetAsMatrix34(), TILT / 3,
                                      planned[1].translation())
    assert_allclose(soles[0].translation(), expected[:, 3], atol=1e-6)


def test_from_liftoff_the_swing_target_allows_only_for_the_tilt_beyond_the_grounds():
    """sole_tilt_reference "liftoff": the base sole's tilt on its first tick of single
    support is the ground's (a slope), on which the swing target is carried as it is;
    only what the sole tilts beyond it moves the target (as "anchor" moves it by all)."""
    resolver, run, planned, left, right = resolver_rig(sole_tilt=True,
                                                       sole_tilt_reference="liftoff")
    slope = np.radians([3.0, 0.0, 0.0])
    pivot = planned[1].translation()
    soles = run(support=2, zmp=right, tilt=slope)  # the ground sampled on tick one
    assert_allclose(soles[0].translation(), planned[0].translation(), atol=1e-6)
    # The loaded sole rolls TILT further on the slope.
    tilt = composed_tilt(TILT, slope)
    soles = run(support=2, zmp=right, tilt=tilt)
    expected = target_for_tilted_base(planned[0].GetAsMatrix34(), tilt, pivot, slope)
    assert_allclose(soles[0].translation(), expected[:, 3], atol=1e-6)
    assert_allclose(relative_tilt(tilt, slope), TILT, atol=1e-12)
    # Carried onto the slope, the target is the planned pose turned by
    # R(tilt)^T R(slope): TILT back whatever the slope, to first order (the second,
    # slope x |TILT| x 0.18 m between the soles, is 4e-5 m).
    back = target_for_tilted_base(planned[0].GetAsMatrix34(), TILT, pivot)
    assert_allclose(expected[:, 3], back[:, 3], atol=5e-5)
    # Double support with 3/4 of the load on the right, then 1/4: the part beyond the
    # slope shrinks to a third, the slope stays.
    run(support=0, zmp=right + 0.25 * (left - right), tilt=-TILT)
    soles = run(support=0, zmp=right + 0.75 * (left - right), tilt=-TILT)
    third = composed_tilt(TILT / 3, slope)
    expected = target_for_tilted_base(planned[0].GetAsMatrix34(), third, pivot, slope)
    assert_allclose(soles[0].translation(), expected[:, 3], atol=1e-6)
    with pytest.raises(ValueError, match="sole_tilt_reference"):
        resolver_rig(sole_tilt=True, sole_tilt_reference="ground")


def test_composed_and_relative_tilts_invert_each_other():
    theta, first = np.array([0.3, -0.2, 0.5]), np.array([0.05, 0.02, 0.0])
    assert_allclose(relative_tilt(composed_tilt(theta, first), first), theta, atol=1e-14)
    assert_allclose(composed_tilt(relative_tilt(theta, first), first), theta, atol=1e-14)
    assert_allclose(relative_tilt(theta, theta), np.zeros(3), atol=1e-14)
    assert_allclose(relative_tilt(TILT, np.zeros(3)), TILT, atol=1e-15)
    assert_allclose(composed_tilt(TILT, np.zeros(3)), TILT, atol=1e-15)


def test_the_force_feedback_raises_the_overloaded_sole():
    resolver, run, planned, left, right = resolver_rig(foot_force_gain=FORCE_GAIN)
    assert resolver.HasInputPort("foot_normal_forces")
    assert not resolver.HasInputPort("base_sole_tilt")
    middle = 0.5 * (left + right)
    planned_z = np.array([pose.translation()[2] for pose in planned])
    soles = run(support=0, zmp=middle, forces=[200.0, 200.0])
    assert_allclose([s.translation()[2] for s in soles], planned_z, atol=1e-9)
    # The left sole carries 100 N more than half: in steady state z = K T 100 N (0.5 mm),
    # the left half of it higher, the right half lower (about the right, the base).
    soles = run(support=0, zmp=middle, forces=[250.0, 150.0], ticks=400)
    z = FORCE_GAIN * 0.1 * 100.0
    difference = soles[0].translation()[2] - soles[1].translation()[2]
    assert difference == pytest.approx(planned_z[0] - planned_z[1] + z, abs=2e-5)


# ----- closed loop -------------------------------------------------------------------

def _scenario(robot, ground, multibody=False):
    scenario = default_scenario(robot)
    scenario.planner.multibody_compensation = multibody
    scenario.robot.sole_sink_compensation = ground
    scenario.robot.sole_tilt_compensation = ground
    scenario.controller.foot_force_difference_gain = FORCE_GAIN if ground else 0.0
    return scenario


def test_g1_lands_when_planned_with_the_ground_compensations(tmp_path):
    """3 G1 steps: the sink and tilt of its narrow stance sole make the swing foot land
    up to 40-70 ms early; with the sink, the tilt and the force feedback compensated
    it lands within 20 ms."""
    lags = {}
    for ground in (False, True):
        out = tmp_path / f"ground_{ground}"
        metrics = run_walk(_scenario("g1", ground), out, steps=3, replay=False)
        assert metrics["steps_completed"] == 3 and not metrics["fell"]
        lags[ground] = touchdown_lags(load_log(out))
    assert lags[False].min() <= -0.03, lags[False]  # measured -40, +10, -40 ms
    assert np.all(np.abs(lags[True]) <= 0.02), lags[True]  # measured +10 ms each


@pytest.mark.slow
@pytest.mark.parametrize("robot", sorted(bundled_robots()))
def test_all_compensations_meet_the_zmp_target(robot, tmp_path):
    """10 steps of each robot's gait with the paper's gains: with the plan,
    the sink, the tilt and the force difference all compensated, step-aligned ZMP RMS
    <= 0.8 cm per axis and the CoM RMS no worse than without any."""
    runs = {on: run_walk(_scenario(robot, on, multibody=on), tmp_path / f"all_{on}",
                         replay=False) for on in (False, True)}
    assert runs[True]["steps_completed"] == 10 and not runs[True]["fell"]
    aligned = np.asarray(runs[True]["zmp_rms_error_step_aligned_m"])
    assert np.all(aligned <= 0.008)  # measured 0.43-0.66 x, 0.54-0.74 y (docs/design/compensations.md)
    assert np.all(np.asarray(runs[True]["com_rms_error_m"])
                  <= np.asarray(runs[False]["com_rms_error_m"]))
