"""The resolver's landed-sole anchor: each new stance sole anchored where the sensors
say it landed (the joints and the IMU's orientation), so landing misses and yaw slips
do not add up on uneven ground."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from resolver_rig import resolver_rig

from drake_walk.config.scenario import Scenario, load_scenario


def _yaw(rotation: RotationMatrix) -> float:
    R = rotation.matrix()
    return math.atan2(R[1, 0], R[0, 0])


def _measured_state(resolver, plant, q0, base_yaw, base_shift):
    """The measured plant state of the nominal posture, its whole body turned by
    `base_yaw` [rad] about z and shifted by `base_shift` [m]."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    body = resolver._body_center
    X_WB = plant.EvalBodyPoseInWorld(context, body)
    turn = RigidTransform(RotationMatrix.MakeZRotation(base_yaw), base_shift)
    plant.SetFreeBodyPose(context, body, turn @ X_WB)
    return np.concatenate([plant.GetPositions(context),
                           np.zeros(plant.num_velocities())])


def test_the_new_stance_sole_is_anchored_where_it_landed():
    resolver, run, planned, left, right = resolver_rig(
        anchor_landed_sole=True, plant_state_size=_state_size())
    plant = resolver._plant
    q0 = resolver.GetOutputPort("q_desired").Eval(run.context).copy()
    yaw, shift = 0.02, [0.3, -0.1, 0.05]  # the robot turned and moved, as a slip does
    resolver.GetInputPort("plant_state").FixValue(
        run.context, _measured_state(resolver, plant, q0, yaw, shift))
    run(support=0, zmp=(left + right) / 2, ticks=5)  # double support: no base change
    assert_allclose(resolver.GetOutputPort("base_sole_pose").Eval(run.context)
                    .translation(), planned[1].translation(), atol=1e-12)
    run(support=1, zmp=left, ticks=1)  # left single support: the left sole is the base
    anchor = resolver.GetOutputPort("base_sole_pose").Eval(run.context)
    assert resolver.GetOutputPort("base_limb").Eval(run.context)[0] == 0
    # Its offset from the old anchor (the right sole, planned) is the measured one:
    # the planned offset turned by the yaw; its height and tilt stay the planned sole's.
    offset = planned[0].translation() - planned[1].translation()
    expected = planned[1].translation() + RotationMatrix.MakeZRotation(yaw) @ offset
    expected[2] = planned[0].translation()[2]
    assert_allclose(anchor.translation(), expected, atol=1e-9)
    assert _yaw(anchor.rotation()) == pytest.approx(_yaw(planned[0].rotation()) + yaw,
                                                    abs=1e-9)
    rpy = RollPitchYaw(anchor.rotation()).vector()
    assert_allclose(rpy[:2], RollPitchYaw(planned[0].rotation()).vector()[:2], atol=1e-9)
    # The commanded model moved with it: its left sole sits on the new anchor.
    poses = run(support=1, zmp=left, ticks=1)
    assert_allclose(poses[0].translation(), anchor.translation(), atol=1e-9)


def test_without_it_the_new_stance_sole_is_anchored_where_the_model_has_it():
    resolver, run, planned, left, right = resolver_rig()
    assert not resolver.HasInputPort("plant_state")
    run(support=1, zmp=left, ticks=1)
    anchor = resolver.GetOutputPort("base_sole_pose").Eval(run.context)
    assert_allclose(anchor.translation(), planned[0].translation(), atol=1e-6)


def test_the_option_needs_the_measured_state_size():
    with pytest.raises(ValueError, match="plant_state_size"):
        resolver_rig(anchor_landed_sole=True)


def _state_size() -> int:
    from humanoid_model import make_humanoid_plant

    plant, _ = make_humanoid_plant()
    return plant.num_positions() + plant.num_velocities()


def test_it_is_off_by_default():
    assert Scenario().robot.anchor_landed_sole is False


@pytest.mark.parametrize("anchored, survives", [
    pytest.param(True, True),
    # Anchored at the commanded pose, the stance sole's yaw slips on the tiles add up
    # unseen (0.9 degrees at the first step, 1.5 at the fifth) and the walk falls.
    pytest.param(False, False, marks=pytest.mark.slow)])
def test_one_centimetre_tiles_seed_0(anchored, survives, tmp_path):
    from drake_walk.runs.walk import run_walk

    scenario_file = tmp_path / "tiles.yaml"
    scenario_file.write_text("ground: {unevenness: 0.01, seed: 0}\n"
                             f"robot: {{anchor_landed_sole: {str(anchored).lower()}}}\n")
    scenario = load_scenario(scenario_file)
    metrics = run_walk(scenario, tmp_path / "walk", replay=False)
    assert metrics["fell"] is (not survives)
    if survives:
        assert metrics["steps_completed"] == metrics["steps_planned"] == 10
        # Measured 2.14, 1.00 cm; the walk without the anchor reached 2.80, 7.70
        # before it fell.
        assert metrics["com_rms_error_m"][1] < 0.02
