"""The dance's hand pose task: its trajectory, its source, and the resolver tracking it
on a 7-DOF arm (kinematic model only; the closed-loop dance is in test_robot_walks)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_walk.config.dance import DanceConfig
from drake_walk.dance import HandTask, envelope, hand_motion
from drake_walk.common.errors import InputError
from drake_walk.robots import load_robot_description, make_robot_plant, nominal_posture
from drake_walk.systems import ArmDanceSource, HandPoseSource, KinematicResolver

TASK = HandTask(arm="left_arm", amplitude=[0.06, 0.0, 0.06],
                phase=[0.0, 0.0, np.pi / 2], period=2.0)
CONFIG = DanceConfig(start_time=0.2, duration=2.6, ramp_time=0.5, hand_task=TASK)


def test_the_hand_velocity_is_the_derivative_of_its_position():
    t = np.linspace(-0.5, 4.5, 5001)
    positions, velocities = hand_motion(TASK, envelope(t, 4.0, 1.0), np.zeros(3), t)
    numeric = np.gradient(positions, t, axis=0)
    assert_allclose(velocities[5:-5], numeric[5:-5], atol=2e-4)
    assert_allclose(positions[t <= 0], 0.0, atol=0)  # at rest before the dance
    assert np.ptp(positions[:, 0]) == pytest.approx(0.12, abs=1e-6)


@pytest.mark.parametrize("change, field", [
    (dict(arm=""), "dance.hand_task.arm"),
    (dict(amplitude=[0.1, 0.0]), "dance.hand_task.amplitude"),
    (dict(period=0.0), "dance.hand_task.period"),
])
def test_a_bad_hand_task_names_its_field(change, field):
    task = HandTask(**{**TASK.__dict__, **change})
    with pytest.raises(InputError, match=field):
        DanceConfig(hand_task=task).validate()


def test_the_resolver_tracks_the_hand_on_a_7_dof_arm_and_keeps_the_com():
    """Talos, the resolver alone on its kinematic model: the left hand follows the task
    (position and orientation), the CoM and both soles stay, the arm within its joint
    limits (the null-space pull keeps it near its nominal posture)."""
    description = load_robot_description("talos")
    plant, robot = make_robot_plant(description)
    gait = description.gait
    q0 = nominal_posture(robot, gait.com_height, gait.half_step_width)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    builder = DiagramBuilder()
    resolver = builder.AddSystem(KinematicResolver(robot, q0, 0.005, gait.com_height,
                                                   hand_task_arm=0))
    layout = robot.arm_layout()
    layout = type(layout)(labels=layout.labels, mirror_signs=(
        (0.0,) * 7, layout.mirror_signs[1]))
    arms = builder.AddSystem(ArmDanceSource(CONFIG, description.dance, layout,
                                            q0[robot.arm_q_indices()]))
    hand_pose = robot.end_frame("left_arm").CalcPoseInWorld(context)
    hand = builder.AddSystem(HandPoseSource(CONFIG, TASK, hand_pose))
    for port in ("arm_positions_desired", "arm_velocities_desired"):
        builder.Connect(arms.GetOutputPort(port), resolver.GetInputPort(port))
    for port in ("hand_pose_desired", "hand_velocity_desired"):
        builder.Connect(hand.GetOutputPort(port), resolver.GetInputPort(port))
    for name, value in (("com_velocity_command", np.zeros(2)),
                        ("body_orientation_desired", np.zeros(3)),
                        ("left_sole_velocity_desired", np.zeros(6)),
                        ("right_sole_velocity_desired", np.zeros(6)),
                        ("support_phase", np.zeros(1))):
        source = builder.AddSystem(ConstantVectorSource(value))
        builder.Connect(source.get_output_port(), resolver.GetInputPort(name))
    for side, sole in zip(("left", "right"), robot.sole_frames()):
        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(
            sole.CalcPoseInWorld(context))))
        builder.Connect(source.get_output_port(),
                        resolver.GetInputPort(f"{side}_sole_pose_desired"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    lower = plant.GetPositionLowerLimits()[robot.limbs["left_arm"].q_indices]
    upper = plant.GetPositionUpperLimits()[robot.limbs["left_arm"].q_indices]
    hand_frame = robot.end_frame("left_arm")
    errors = []
    for t in np.arange(0.1, 3.0, 0.1):
        simulator.AdvanceTo(t)
        q = resolver.GetOutputPort("q_desired").Eval(resolver.GetMyContextFromRoot(root))
        plant.SetPositions(context, q)
        desired, _ = hand.sample(t)
        pose = hand_frame.CalcPoseInWorld(context)
        errors.append(np.linalg.norm(pose.translation() - desired[0]))
        assert_allclose(pose.rotation().matrix(), hand_pose.rotation().matrix(),
                        atol=2e-3)
        # (The CoM velocity is commanded, its position not fed back here: it drifts
        # by the integration's O(dt^2) per tick.)
        assert_allclose(plant.CalcCenterOfMassPositionInWorld(context)[:2], 0.0,
                        atol=1e-3)
        for sole, y in zip(robot.sole_frames(), (gait.half_step_width,
                                                 -gait.half_step_width)):
            assert_allclose(sole.CalcPoseInWorld(context).translation(), [0.0, y, 0.0],
                            atol=1e-6)
        q_arm = q[robot.limbs["left_arm"].q_indices]
        assert np.all(q_arm > lower) and np.all(q_arm < upper)
    assert max(errors) < 1.5e-3  # the feedback's lag at 40 1/s on a 19 cm/s hand
