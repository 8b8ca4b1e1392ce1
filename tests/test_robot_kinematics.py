"""Every bundled robot: it loads, stands, and Drake referees Eq. 19-27 on it.

The humanoid's own, finer checks are in test_com_jacobian.py; here the same referee
(Drake's CoM Jacobian and frame Jacobians) runs on every bundled robot, including the
7-DOF arms (a redundant limb: damped pseudo-inverse plus a null-space pull) and the
joints of no limb (held: zero rate).
"""

import numpy as np
import pytest
from drake_referee import drake_com_velocity, drake_end_velocity, full_velocity
from numpy.testing import assert_allclose
from pydrake.multibody.tree import JacobianWrtVariable

from drake_walk.kinematics.com_jacobian import (
    JointVelocity,
    LimbVelocity,
    body_kinematics,
    body_to_limb_transform,
    com_jacobian_with_embedded_motion,
    com_velocity_whole_body,
    resolve,
)
from drake_walk.kinematics.planted_leg import PlantedLegResolver
from drake_walk.robots import bundled_robots, load_robot_description, make_robot_plant
from drake_walk.robots import nominal_posture as robot_nominal_posture

ROBOTS = sorted(bundled_robots())
SEEDS = range(3)


@pytest.fixture(scope="module", params=ROBOTS)
def model(request):
    description = load_robot_description(request.param)
    plant, robot = make_robot_plant(description)
    q0 = robot_nominal_posture(robot, description.gait.com_height,
                               description.gait.half_step_width)
    return plant, robot, q0


def _random_context(plant, robot, q0, rng):
    """The nominal posture, limb joints perturbed by up to 0.3 rad, the base turned and
    moved; the joints of no limb where they are held."""
    q = q0.copy()
    for limb in robot.limbs.values():
        q[limb.q_indices] += rng.uniform(-0.3, 0.3, len(limb.q_indices))
    quaternion = rng.normal(size=4)
    q[robot.floating_q_indices()[:4]] = quaternion / np.linalg.norm(quaternion)
    q[robot.floating_q_indices()[4:]] = rng.uniform(-0.5, 0.5, 3)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def _limb_names(robot):
    legs = tuple(leg.name for leg in robot.legs)
    arms = tuple(arm.name for arm in robot.arms)
    return legs, arms


def test_the_robot_loads_with_its_limbs_and_stands_at_its_com(model):
    plant, robot, q0 = model
    legs, arms = _limb_names(robot)
    assert len(legs) == 2 and len(arms) == 2
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    assert_allclose(plant.CalcCenterOfMassPositionInWorld(context),
                    [0.0, 0.0, robot.description.gait.com_height], atol=1e-6)
    for sole, y in zip(robot.sole_frames(), (1.0, -1.0)):
        pose = sole.CalcPoseInWorld(context)
        assert_allclose(pose.translation(),
                        [0.0, y * robot.description.gait.half_step_width, 0.0], atol=1e-6)
        assert_allclose(pose.rotation().matrix(), np.eye(3), atol=1e-5)
    # The held joints sit at their held angles.
    held = robot.held_q_indices()
    assert_allclose(q0[held], list(robot.description.held_joints.values()), atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_whole_body_com_velocity_equals_drake(model, seed):
    """Eq. (21) with arbitrary body and limb rates (held joints still) is Drake's."""
    plant, robot, q0 = model
    rng = np.random.default_rng(seed)
    context = _random_context(plant, robot, q0, rng)
    kin = body_kinematics(robot, context)
    body_velocity = rng.normal(size=6)
    qdot = {name: rng.normal(size=len(limb.v_indices)) for name, limb in robot.limbs.items()}
    assert_allclose(com_velocity_whole_body(kin, body_velocity, qdot),
                    drake_com_velocity(plant, context, full_velocity(robot, body_velocity,
                                                                       qdot)), atol=1e-9)


@pytest.mark.parametrize("base_index", (0, 1))
@pytest.mark.parametrize("seed", SEEDS)
def test_embedded_com_jacobian_predictsdrake_com_velocity(model, base_index, seed):
    """Eq. (23)/(24) on a moving and a planted base: the other leg and one arm (7-DOF:
    pseudo-inverse plus null-space rates) carry end-point motions, the other arm a
    joint-space one."""
    plant, robot, q0 = model
    rng = np.random.default_rng(100 + seed)
    context = _random_context(plant, robot, q0, rng)
    kin = body_kinematics(robot, context)
    legs, arms = _limb_names(robot)
    base, other_leg = legs[base_index], legs[1 - base_index]
    task_arm, joint_arm = arms[0], arms[1]
    n_task = len(robot.limbs[task_arm].v_indices)
    motions = {other_leg: LimbVelocity(rng.normal(size=6)),
               joint_arm: JointVelocity(rng.normal(size=len(robot.limbs[joint_arm]
                                                           .v_indices))),
               task_arm: LimbVelocity(rng.normal(size=6), rng.normal(size=n_task))}
    qdot_base = rng.normal(size=6)
    for base_velocity in (np.zeros(6), rng.normal(size=6)):
        J_emc, embedded = com_jacobian_with_embedded_motion(kin, base, motions,
                                                            base_velocity)
        limb_1 = kin.limbs[base]
        x_o = body_to_limb_transform(limb_1.end_position - kin.body_position) @ (
            base_velocity - limb_1.jacobian @ qdot_base)
        qdot = {base: qdot_base}
        for name, motion in motions.items():
            if isinstance(motion, JointVelocity):
                qdot[name] = motion.qdot
                continue
            limb = kin.limbs[name]
            X_inv = np.linalg.inv(body_to_limb_transform(limb.end_position
                                                         - kin.body_position))
            J_plus = np.linalg.pinv(limb.jacobian)  # the inverse for a 6-DOF leg
            qdot[name] = J_plus @ (motion.end_velocity - X_inv @ x_o)
            if motion.null_space_velocity is not None:
                z = motion.null_space_velocity
                qdot[name] += z - J_plus @ limb.jacobian @ z
        v = full_velocity(robot, x_o, qdot)
        assert_allclose(J_emc @ qdot_base + embedded,
                        drake_com_velocity(plant, context, v), atol=1e-9)
        assert_allclose(drake_end_velocity(plant, context, robot.end_frame(base), v),
                        base_velocity, atol=1e-9)
        # The 7-DOF hand moves as asked whatever its null-space rates.
        assert_allclose(drake_end_velocity(plant, context, robot.end_frame(task_arm), v),
                        motions[task_arm].end_velocity, atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_resolution_reproduces_every_command_in_drake(model, seed):
    """resolve: the commanded CoM velocity, body angular velocity, swing sole and hand
    velocities come out of Drake's Jacobians; the base sole is still; the redundant
    arm's rates are the minimum-norm ones plus exactly the projected null-space pull."""
    plant, robot, q0 = model
    rng = np.random.default_rng(200 + seed)
    context = _random_context(plant, robot, q0, rng)
    kin = body_kinematics(robot, context)
    legs, arms = _limb_names(robot)
    base, other_leg = legs[1], legs[0]
    task_arm, joint_arm = arms[1], arms[0]
    n_task = len(robot.limbs[task_arm].v_indices)
    pull = rng.normal(size=n_task)
    com_velocity, body_angular_velocity = rng.normal(size=3) * 0.3, rng.normal(size=3)
    motions = {other_leg: LimbVelocity(rng.normal(size=6)),
               task_arm: LimbVelocity(rng.normal(size=6), pull),
               joint_arm: JointVelocity(rng.normal(size=len(robot.limbs[joint_arm]
                                                           .v_indices)))}
    result = resolve(kin, base, com_velocity, body_angular_velocity, motions)
    assert all(d == 0.0 for d in result.damping.values())
    v = full_velocity(robot, result.body_velocity, result.qdot)
    assert_allclose(drake_com_velocity(plant, context, v), com_velocity, atol=1e-9)
    assert_allclose(drake_end_velocity(plant, context, robot.end_frame(base), v),
                    np.zeros(6), atol=1e-9)
    body_spatial = plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, robot.body_center_frame(), np.zeros(3),
        plant.world_frame(), plant.world_frame()) @ v
    assert_allclose(body_spatial[:3], body_angular_velocity, atol=1e-9)
    for name in (other_leg, task_arm):
        assert_allclose(drake_end_velocity(plant, context, robot.end_frame(name), v),
                        motions[name].end_velocity, atol=1e-9)
    if n_task > 6:
        J = kin.limbs[task_arm].jacobian
        without_pull = resolve(kin, base, com_velocity, body_angular_velocity,
                               {**motions, task_arm: LimbVelocity(
                                   motions[task_arm].end_velocity)}).qdot[task_arm]
        null_projector = np.eye(n_task) - np.linalg.pinv(J) @ J
        projected = null_projector @ pull
        assert np.linalg.norm(projected) > 0.1
        # In the null space the two answers differ by the projected pull, which the
        # hand does not feel (the rest of the difference: the base leg's rates, which
        # the pull's share of the CoM changes, seen through the arm's coupling).
        assert_allclose(null_projector @ (result.qdot[task_arm] - without_pull),
                        projected, atol=1e-9)
        assert_allclose(J @ projected, np.zeros(6), atol=1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_fast_path_agrees_with_the_general_path(model, seed):
    """PlantedLegResolver (what the diagrams run) gives resolve's v to 1e-12 on every
    robot: the arms in joint space, the joints of no limb at zero rate."""
    plant, robot, q0 = model
    rng = np.random.default_rng(300 + seed)
    context = _random_context(plant, robot, q0, rng)
    legs, arms = _limb_names(robot)
    kin = body_kinematics(robot, context, legs)
    fast = PlantedLegResolver(robot)
    fast.update(context)
    sizes = [len(robot.limbs[a].v_indices) for a in arms]
    commands = (rng.normal(size=3) * 0.3, rng.normal(size=3) * 0.5, rng.normal(size=6),
                rng.normal(size=sum(sizes)))
    for base_index in (0, 1):
        base, other = legs[base_index], legs[1 - base_index]
        arm_rates = np.split(commands[3], np.cumsum(sizes)[:-1])
        motions = {other: LimbVelocity(commands[2]),
                   **{a: JointVelocity(r) for a, r in zip(arms, arm_rates)}}
        result = resolve(kin, base, commands[0], commands[1], motions)
        v_general = full_velocity(robot, result.body_velocity, result.qdot)
        v_fast = fast.resolve(base, *commands)
        assert_allclose(v_fast, v_general, rtol=0, atol=1e-12)
        assert_allclose(v_fast[robot.held_v_indices()], 0.0, atol=0)


@pytest.mark.parametrize("arm_index", (0, 1))
@pytest.mark.parametrize("seed", SEEDS)
def test_the_fast_path_with_a_hand_task_agrees_with_the_general_path(model, arm_index,
                                                                     seed):
    """PlantedLegResolver with one arm's hand as an end-point motion (a dance's hand
    task): resolve's v to 1e-12, its null-space pull included, and Drake sees the hand
    move as commanded."""
    plant, robot, q0 = model
    rng = np.random.default_rng(400 + seed)
    context = _random_context(plant, robot, q0, rng)
    legs, arms = _limb_names(robot)
    kin = body_kinematics(robot, context, legs + (arms[arm_index],))
    fast = PlantedLegResolver(robot, hand_task_arm=arm_index)
    fast.update(context)
    sizes = [len(robot.limbs[a].v_indices) for a in arms]
    com_velocity, body_angular_velocity = rng.normal(size=3) * 0.3, rng.normal(size=3)
    other_velocity, arm_qdot = rng.normal(size=6), rng.normal(size=sum(sizes))
    hand_velocity = rng.normal(size=6)
    for base_index in (0, 1):
        base, other = legs[base_index], legs[1 - base_index]
        arm_rates = np.split(arm_qdot, np.cumsum(sizes)[:-1])
        motions = {other: LimbVelocity(other_velocity)}
        for k, (name, rates) in enumerate(zip(arms, arm_rates)):
            motions[name] = (LimbVelocity(hand_velocity, rates) if k == arm_index
                             else JointVelocity(rates))
        result = resolve(kin, base, com_velocity, body_angular_velocity, motions)
        v_general = full_velocity(robot, result.body_velocity, result.qdot)
        v_fast = fast.resolve(base, com_velocity, body_angular_velocity, other_velocity,
                              arm_qdot, hand_velocity=hand_velocity)
        assert_allclose(v_fast, v_general, rtol=0, atol=1e-12)
        assert fast.damping == pytest.approx(result.damping, abs=1e-15)
        assert_allclose(drake_com_velocity(plant, context, v_fast), com_velocity,
                        atol=1e-9)
        if result.damping[arms[arm_index]] == 0.0:  # (a damped hand lags, by design)
            assert_allclose(drake_end_velocity(
                plant, context, robot.end_frame(arms[arm_index]), v_fast),
                hand_velocity, atol=1e-9)
