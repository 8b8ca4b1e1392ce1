"""The CoM Jacobian with embedded motion against Drake, the referee (issue: Sec. IV)."""

import numpy as np
import pytest
from drake_referee import drake_com_velocity, drake_end_velocity, full_velocity
from humanoid_model import LIMB_NAMES, make_humanoid_plant, nominal_posture
from numpy.testing import assert_allclose
from pydrake.multibody.tree import JacobianWrtVariable

from drake_walk.kinematics.com_jacobian import (
    JointVelocity,
    LimbVelocity,
    body_kinematics,
    body_rotation_transform,
    body_to_limb_transform,
    com_jacobian_with_embedded_motion,
    com_velocity_whole_body,
    damped_inverse,
    damped_solve,
    limb_to_limb_transform,
    resolve,
    skew,
)
from drake_walk.kinematics.planted_leg import PlantedLegResolver

BASES = ("left_leg", "right_leg")
SEEDS = range(6)


@pytest.fixture(scope="module")
def model():
    plant, humanoid = make_humanoid_plant()
    return plant, humanoid, nominal_posture(humanoid)


def random_configuration(plant, humanoid, q_nominal, rng):
    """The nominal posture, joints perturbed by up to 0.3 rad, base rotated and moved."""
    q = q_nominal.copy()
    for limb in humanoid.limbs.values():
        q[limb.q_indices] += rng.uniform(-0.3, 0.3, 6)
    quaternion = rng.normal(size=4)
    q[humanoid.floating_q_indices()[:4]] = quaternion / np.linalg.norm(quaternion)
    q[humanoid.floating_q_indices()[4:]] = rng.uniform(-0.5, 0.5, 3)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def stretched_knees_context(plant, q_nominal):
    """Both legs straight (hip pitch, knee, ankle pitch at 0): the legs' Jacobians are
    singular there."""
    q = q_nominal.copy()
    for side in ("left", "right"):
        for joint in ("hip_pitch", "knee", "ankle_pitch"):
            q[plant.GetJointByName(f"{side}_{joint}").position_start()] = 0.0
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def test_transforms_match_their_definitions():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=3)
    assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-15)
    X_1, X_i = body_to_limb_transform(a), body_to_limb_transform(b)
    assert_allclose(limb_to_limb_transform(a, b), np.linalg.inv(X_i) @ X_1, atol=1e-14)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    X_o = body_rotation_transform(R)
    assert_allclose(X_o[:3, :3], R)
    assert_allclose(X_o[3:, 3:], R)
    assert_allclose(X_o[:3, 3:], 0)


@pytest.mark.parametrize("seed", SEEDS)
def test_limb_jacobian_is_the_body_frame_jacobian_rotated_to_world(model, seed):
    """J_i = X_o oJ_i (Eq. 17): Drake's body-frame Jacobian rotated by R_o."""
    plant, humanoid, q_nominal = model
    context = random_configuration(plant, humanoid, q_nominal,
                                   np.random.default_rng(seed))
    kin = body_kinematics(humanoid, context)
    body = humanoid.body_center_frame()
    X_o = body_rotation_transform(kin.body_rotation)
    for name in LIMB_NAMES:
        limb = humanoid.limbs[name]
        J_body = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, humanoid.end_frame(name), np.zeros(3),
            body, body)[:, limb.v_indices]
        oJ = np.vstack([J_body[3:], J_body[:3]])
        assert_allclose(kin.limbs[name].jacobian, X_o @ oJ, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_whole_body_com_velocity_equals_drake(model, seed):
    """Eq. (21) with arbitrary body and limb velocities equals Drake's J_com v."""
    plant, humanoid, q_nominal = model
    rng = np.random.default_rng(seed)
    context = random_configuration(plant, humanoid, q_nominal, rng)
    kin = body_kinematics(humanoid, context)
    body_velocity = rng.normal(size=6)
    qdot = {name: rng.normal(size=6) for name in LIMB_NAMES}
    v = full_velocity(humanoid, body_velocity, qdot)
    assert_allclose(com_velocity_whole_body(kin, body_velocity, qdot),
                    drake_com_velocity(plant, context, v), atol=1e-9)


@pytest.mark.parametrize("base", BASES)
@pytest.mark.parametrize("seed", SEEDS)
def test_embedded_com_jacobian_predicts_drake_com_velocity(model, base, seed):
    """Eq. (23)/(24): cdot = J_emc qdot_1 + embedded, for moving and planted bases.

    The other limbs move as Eq. (19) says for their end-point velocities (legs) or
    follow joint-space motions (arms); the base sole has velocity xdot_1.
    """
    plant, humanoid, q_nominal = model
    rng = np.random.default_rng(100 + seed)
    context = random_configuration(plant, humanoid, q_nominal, rng)
    kin = body_kinematics(humanoid, context)
    other_leg = BASES[1 - BASES.index(base)]
    motions = {other_leg: LimbVelocity(rng.normal(size=6)),
               "left_arm": JointVelocity(rng.normal(size=6)),
               "right_arm": LimbVelocity(rng.normal(size=6))}
    qdot_base = rng.normal(size=6)
    for base_velocity in (np.zeros(6), rng.normal(size=6)):
        J_emc, embedded = com_jacobian_with_embedded_motion(kin, base, motions,
                                                            base_velocity)
        assert J_emc.shape == (3, 6)
        # The whole-body velocity this implies, by Eq. (22) and Eq. (19).
        limb_1 = kin.limbs[base]
        x_o = body_to_limb_transform(limb_1.end_position - kin.body_position) @ (
            base_velocity - limb_1.jacobian @ qdot_base)
        qdot = {base: qdot_base}
        for name, motion in motions.items():
            if isinstance(motion, JointVelocity):
                qdot[name] = motion.qdot
            else:
                limb = kin.limbs[name]
                X_inv = np.linalg.inv(body_to_limb_transform(
                    limb.end_position - kin.body_position))
                qdot[name] = np.linalg.solve(limb.jacobian,
                                             motion.end_velocity - X_inv @ x_o)
        v = full_velocity(humanoid, x_o, qdot)
        assert_allclose(J_emc @ qdot_base + embedded,
                        drake_com_velocity(plant, context, v), atol=1e-9)
        assert_allclose(drake_end_velocity(plant, context, humanoid.end_frame(base), v),
                        base_velocity, atol=1e-9)


@pytest.mark.parametrize("base", BASES)
@pytest.mark.parametrize("seed", SEEDS)
def test_resolution_reproduces_every_command_in_drake(model, base, seed):
    """The resolved velocities give the commanded CoM velocity, body angular velocity
    and every embedded limb velocity, with the base sole at rest (checked by Drake)."""
    plant, humanoid, q_nominal = model
    rng = np.random.default_rng(200 + seed)
    context = random_configuration(plant, humanoid, q_nominal, rng)
    kin = body_kinematics(humanoid, context)
    other_leg = BASES[1 - BASES.index(base)]
    com_velocity = rng.normal(size=3) * 0.3
    body_angular_velocity = rng.normal(size=3) * 0.5
    motions = {other_leg: LimbVelocity(rng.normal(size=6)),
               "left_arm": LimbVelocity(rng.normal(size=6)),
               "right_arm": JointVelocity(rng.normal(size=6))}
    result = resolve(kin, base, com_velocity, body_angular_velocity, motions)
    assert all(d == 0.0 for d in result.damping.values())
    v = full_velocity(humanoid, result.body_velocity, result.qdot)
    assert_allclose(drake_com_velocity(plant, context, v), com_velocity, atol=1e-9)
    base_velocity = drake_end_velocity(plant, context, humanoid.end_frame(base), v)
    assert_allclose(base_velocity, np.zeros(6), atol=1e-9)
    body_spatial = plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, humanoid.body_center_frame(), np.zeros(3),
        plant.world_frame(), plant.world_frame()) @ v
    assert_allclose(body_spatial[:3], body_angular_velocity, atol=1e-9)
    for name, motion in motions.items():
        if isinstance(motion, LimbVelocity):
            assert_allclose(
                drake_end_velocity(plant, context, humanoid.end_frame(name), v),
                motion.end_velocity, atol=1e-9)
        else:
            assert_allclose(v[humanoid.limbs[name].v_indices], motion.qdot, atol=1e-12)


def test_stretched_knee_is_damped_not_nan(model):
    """At a stretched knee the leg Jacobian is singular: finite answer, damping > 0."""
    plant, humanoid, q_nominal = model
    context = stretched_knees_context(plant, q_nominal)
    kin = body_kinematics(humanoid, context)
    result = resolve(kin, "right_leg", np.array([0.0, 0.0, 0.1]), np.zeros(3),
                     {"left_leg": LimbVelocity(np.array([0, 0, 0.1, 0, 0, 0.0])),
                      "left_arm": JointVelocity(np.zeros(6)),
                      "right_arm": JointVelocity(np.zeros(6))})
    assert result.damping["right_leg"] > 0
    assert result.damping["left_leg"] > 0
    for qdot in result.qdot.values():
        assert np.all(np.isfinite(qdot))


def test_damped_solve_is_exact_when_well_conditioned_and_bounded_when_singular():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    b = rng.normal(size=6)
    x, damping = damped_solve(A, b)
    assert damping == 0.0
    assert_allclose(A @ x, b, atol=1e-12)
    A[:, 0] = A[:, 1]  # singular
    x, damping = damped_solve(A, b)
    assert damping == pytest.approx(1e-2)
    assert np.all(np.isfinite(x)) and np.linalg.norm(x) < 1e4


# ----- the fast path (PlantedLegResolver) against the general path ----------------------


def _general_velocity(humanoid, kin, base, com_velocity, body_angular_velocity,
                      other_leg_velocity, arm_qdot):
    other_leg = BASES[1 - BASES.index(base)]
    motions = {other_leg: LimbVelocity(other_leg_velocity),
               "left_arm": JointVelocity(arm_qdot[:6]),
               "right_arm": JointVelocity(arm_qdot[6:])}
    result = resolve(kin, base, com_velocity, body_angular_velocity, motions)
    return full_velocity(humanoid, result.body_velocity, result.qdot), result.damping


def _check_fast_path_agrees(plant, humanoid, context, rng, base, expect_damped=False):
    kin = body_kinematics(humanoid, context, BASES)
    fast = PlantedLegResolver(humanoid)
    fast.update(context)
    # The snapshot is the general path's.
    assert_allclose(fast.com, kin.com, rtol=0, atol=1e-15)
    assert_allclose(fast.body_position, kin.body_position, rtol=0, atol=1e-15)
    assert_allclose(fast.body_rotation, kin.body_rotation, rtol=0, atol=1e-15)
    for k, name in enumerate(BASES):
        limb = kin.limbs[name]
        assert_allclose(fast.leg_jacobian[k], limb.jacobian, rtol=0, atol=0)
        assert_allclose(fast.sole_position(k), limb.end_position, rtol=0, atol=1e-15)
        assert_allclose(fast.sole_rotation(k), limb.end_rotation, rtol=0, atol=1e-15)
    commands = (rng.normal(size=3) * 0.3, rng.normal(size=3) * 0.5, rng.normal(size=6),
                rng.normal(size=12))
    v_general, damping = _general_velocity(humanoid, kin, base, *commands)
    v_out = np.full(plant.num_velocities(), np.nan)
    v_fast = fast.resolve(base, *commands, v=v_out)
    assert v_fast is v_out
    assert_allclose(v_fast, v_general, rtol=0, atol=1e-12)
    assert fast.damping == pytest.approx(damping, abs=1e-15)
    assert (min(fast.damping.values()) > 0) == expect_damped
    return v_fast


@pytest.mark.parametrize("base", BASES)
@pytest.mark.parametrize("seed", SEEDS)
def test_planted_leg_resolver_agrees_with_the_general_path(model, base, seed):
    """The fast path (planted base, other leg's sole velocity, arms in joint space)
    gives the general path's v to 1e-12, and Drake's referee agrees with it."""
    plant, humanoid, q_nominal = model
    rng = np.random.default_rng(300 + seed)
    context = random_configuration(plant, humanoid, q_nominal, rng)
    v = _check_fast_path_agrees(plant, humanoid, context, rng, base)
    assert_allclose(drake_end_velocity(plant, context, humanoid.end_frame(base), v),
                    np.zeros(6), atol=1e-9)


@pytest.mark.parametrize("base", BASES)
def test_planted_leg_resolver_agrees_when_damped(model, base):
    """At stretched knees both solves are damped, on both paths alike."""
    plant, humanoid, q_nominal = model
    context = stretched_knees_context(plant, q_nominal)
    _check_fast_path_agrees(plant, humanoid, context, np.random.default_rng(9), base,
                            expect_damped=True)


def test_planted_leg_resolver_reuses_nothing_stale(model):
    """One resolver, many configurations and both bases in turn: every tick's answer is
    the general path's (its work arrays keep nothing from the tick before)."""
    plant, humanoid, q_nominal = model
    fast = PlantedLegResolver(humanoid)
    rng = np.random.default_rng(11)
    for k in range(8):
        context = random_configuration(plant, humanoid, q_nominal, rng)
        base = BASES[k % 2]
        kin = body_kinematics(humanoid, context, BASES)
        commands = (rng.normal(size=3), rng.normal(size=3), rng.normal(size=6),
                    rng.normal(size=12))
        fast.update(context)
        assert_allclose(fast.resolve(base, *commands),
                        _general_velocity(humanoid, kin, base, *commands)[0],
                        rtol=0, atol=1e-12)


@pytest.mark.parametrize("smallest", [0.1, 1.5e-3, 1.05e-3, 5e-4, 0.0])
def test_damped_inverse_is_the_svd_rule(smallest):
    rng = np.random.default_rng(13)
    U, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    V, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    s = np.array([2.0, 1.0, 0.5, 0.3, 0.2, smallest])
    G, damping = damped_inverse(U @ np.diag(s) @ V.T)
    lam = 0.0 if smallest >= 1e-3 else 1e-2 * np.sqrt(1 - (smallest / 1e-3) ** 2)
    assert damping == pytest.approx(lam, abs=1e-15)
    assert_allclose(G, V @ np.diag(s / (s**2 + lam**2)) @ U.T, rtol=0, atol=1e-9)
    assert np.all(np.isfinite(G))
