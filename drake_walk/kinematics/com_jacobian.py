"""The CoM Jacobian with embedded motion (paper Sec. IV, Eq. 14-27): the algebra.

Plain functions over a kinematics snapshot of the robot. Spatial velocities follow
the paper's order, [linear; angular] = [v; omega], in world coordinates; Drake's
Jacobians ([omega; v]) are reordered once, in `limb_kinematics`.

The base limb (index 1 in the paper) is a leg whose sole moves with a given spatial
velocity xdot_1 (zero when it is planted). Every other limb i carries an embedded
motion: a world-frame end-point velocity xdot_i (a swing foot, a planted foot, a hand
task) or a joint-space velocity qdot_i (arm joint trajectories).
"""

from dataclasses import dataclass, field

import numpy as np
from pydrake.math import inv as _lu_inverse
from pydrake.multibody.tree import JacobianWrtVariable

# Below this smallest singular value a limb's Jacobian is treated as near singular and
# solved by damped least squares (Nakamura and Hanafusa's variable damping).
SINGULAR_VALUE_THRESHOLD = 1e-3
MAX_DAMPING = 1e-2

# Rows of Drake's [omega; v] that give the paper's [v; omega].
DRAKE_TO_PAPER_ROWS = np.array([3, 4, 5, 0, 1, 2])


@dataclass
class LimbKinematics:
    """One limb at one configuration, in world coordinates."""

    jacobian: np.ndarray | None  # J_i = X_o oJ_i (6 x n_i), [v; omega] of the end
    # point; None if body_kinematics was told the limb needs none (joint-space motion)
    com_jacobian: np.ndarray  # R_o oJ_ci (3 x n_i): this limb's share of cdot
    end_position: np.ndarray  # end point in world (3)
    end_rotation: np.ndarray  # end frame orientation in world (3 x 3)


@dataclass
class BodyKinematics:
    """The whole body at one configuration: body center, CoM and every limb."""

    body_position: np.ndarray  # r_o, body center origin in world (3)
    body_rotation: np.ndarray  # R_o (3 x 3)
    com: np.ndarray  # c, whole-body CoM in world (3)
    limbs: dict[str, LimbKinematics]


@dataclass
class LimbVelocity:
    """An embedded motion given as the end point's world velocity [v; omega] (6).

    A redundant limb (more than 6 joints: a 7-DOF arm) resolves it by the damped
    pseudo-inverse of its Jacobian, plus `null_space_velocity` (joint rates, n_i)
    projected into the Jacobian's null space: the pull to its nominal posture, which
    leaves the end point's motion as it is."""

    end_velocity: np.ndarray
    null_space_velocity: np.ndarray | None = None


def redundant_limb_solve(jacobian: np.ndarray, rhs: np.ndarray,
                         null_space_velocity: np.ndarray | None = None
                         ) -> tuple[np.ndarray, np.ndarray, float]:
    """(J^+ rhs, the null-space term (I - J^+ J) z, lambda) for a limb's J (6 x n).

    J^+ is the damped pseudo-inverse (damped_inverse: exact away from singularity, for
    a square J its inverse, and the null-space term is then zero). `rhs` may hold
    several columns."""
    inverse, damping = damped_inverse(jacobian)
    null_term = np.zeros(jacobian.shape[1])
    if null_space_velocity is not None and jacobian.shape[1] > jacobian.shape[0]:
        z = np.asarray(null_space_velocity, dtype=float)
        null_term = z - inverse @ (jacobian @ z)
    return inverse @ rhs, null_term, damping


@dataclass
class JointVelocity:
    """An embedded motion given directly in joint space (n_i)."""

    qdot: np.ndarray


@dataclass
class Resolution:
    """The resolved whole-body velocity."""

    qdot: dict[str, np.ndarray]  # per limb joint velocities
    body_velocity: np.ndarray  # xdot_o = [rdot_o; omega_o] in world (6)
    damping: dict[str, float] = field(default_factory=dict)  # lambda used, per solve


def skew(vector: np.ndarray) -> np.ndarray:
    """[v x], the cross-product matrix: skew(a) @ b == np.cross(a, b)."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def body_to_limb_transform(r_i: np.ndarray) -> np.ndarray:
    """X_i of Eq. (16); r_i = R_o or_i, from the body center to the end point."""
    X = np.eye(6)
    X[:3, 3:] = skew(r_i)
    return X


def body_rotation_transform(R_o: np.ndarray) -> np.ndarray:
    """X_o of Eq. (17): block-diagonal R_o, mapping body-frame twists to world."""
    X = np.zeros((6, 6))
    X[:3, :3] = R_o
    X[3:, 3:] = R_o
    return X


def limb_to_limb_transform(r_1: np.ndarray, r_i: np.ndarray) -> np.ndarray:
    """X_i1 = X_i^-1 X_1 of Eq. (20), from the two end points' offsets r_1 and r_i."""
    return body_to_limb_transform(r_1 - r_i)


def damped_inverse(A: np.ndarray, threshold: float = SINGULAR_VALUE_THRESHOLD,
                   max_damping: float = MAX_DAMPING) -> tuple[np.ndarray, float]:
    """G with x = G b the damped-least-squares solution of A x = b; returns (G, lambda).

    Away from singularity (smallest singular value >= threshold) lambda is 0 and G is
    A^-1; below it, lambda^2 = (1 - (s_min / threshold)^2) max_damping^2, which grows
    smoothly to max_damping, and G = V diag(s / (s^2 + lambda^2)) U^T stays finite at a
    singular A.

    A square A is tried first by its inverse (LU): s_min >= 1 / ||A^-1||_F, so when that
    bound clears the threshold, lambda is 0 and A^-1 is the answer (the SVD's to
    round-off) at a fraction of the SVD's cost. Otherwise the SVD decides.
    """
    if A.shape[0] == A.shape[1]:
        # Drake's (Eigen's) LU inverse: ~1 us against ~3.5 for np.linalg.inv at 6 x 6.
        # At an exactly singular A it holds inf or NaN, which fail the test below.
        inverse = _lu_inverse(A)
        flat = inverse.ravel(order="K")
        if flat.dot(flat) * threshold**2 <= 1.0:  # ||A^-1||_F^2 <= 1 / threshold^2
            return inverse, 0.0
    U, s, Vt = np.linalg.svd(A, full_matrices=False)
    s_min = s[-1]
    damping = 0.0
    if s_min < threshold:
        damping = max_damping * np.sqrt(1.0 - (s_min / threshold) ** 2)
    gains = s / (s**2 + damping**2)
    return (Vt.T * gains) @ U.T, float(damping)


def damped_solve(A: np.ndarray, b: np.ndarray,
                 threshold: float = SINGULAR_VALUE_THRESHOLD,
                 max_damping: float = MAX_DAMPING) -> tuple[np.ndarray, float]:
    """x with A x = b, by damped least squares near singularity; returns (x, lambda).

    x = G b with (G, lambda) from `damped_inverse`: the exact solution when the smallest
    singular value of A is >= threshold, the damped one below it.
    """
    inverse, damping = damped_inverse(A, threshold, max_damping)
    return inverse @ b, damping


def limb_kinematics(plant, context, end_frame, v_indices,
                    com_jacobian_full: np.ndarray,
                    with_jacobian: bool = True) -> LimbKinematics:
    """J_i, R_o oJ_ci and the end pose of one limb (from Drake's Jacobians).

    With `with_jacobian` False, J_i is not computed (None): a limb that only moves in
    joint space (JointVelocity) needs just its CoM Jacobian.
    """
    jacobian = None
    if with_jacobian:
        world = plant.world_frame()
        J_spatial = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, end_frame, np.zeros(3), world, world)
        jacobian = J_spatial[DRAKE_TO_PAPER_ROWS[:, np.newaxis], v_indices]
    pose = end_frame.CalcPoseInWorld(context)
    return LimbKinematics(
        jacobian=jacobian, com_jacobian=com_jacobian_full[:, v_indices],
        end_position=pose.translation(), end_rotation=pose.rotation().matrix())


def body_kinematics(robot, context, jacobian_limbs=None) -> BodyKinematics:
    """A kinematics snapshot of `robot` at the configuration held in `context`.

    The plant must hold the robot alone (its CoM is the plant's CoM).
    `jacobian_limbs` names the limbs whose end-point Jacobian J_i is computed (default:
    all); the others get None. The base limb and every limb with an end-point motion
    (LimbVelocity) need J_i; a limb with a joint-space motion (JointVelocity) does not.
    """
    plant = robot.plant
    world = plant.world_frame()
    com_jacobian_full = plant.CalcJacobianCenterOfMassTranslationalVelocity(
        context, JacobianWrtVariable.kV, world, world)
    body_frame = robot.body_center_frame()
    body_pose = body_frame.CalcPoseInWorld(context)
    limbs = {
        name: limb_kinematics(plant, context, robot.end_frame(name),
                              limb.v_indices, com_jacobian_full,
                              jacobian_limbs is None or name in jacobian_limbs)
        for name, limb in robot.limbs.items()}
    return BodyKinematics(
        body_position=body_pose.translation(),
        body_rotation=body_pose.rotation().matrix(),
        com=plant.CalcCenterOfMassPositionInWorld(context), limbs=limbs)


def com_velocity_whole_body(kin: BodyKinematics, body_velocity: np.ndarray,
                            qdot: dict[str, np.ndarray]) -> np.ndarray:
    """cdot from Eq. (21): body center motion plus every limb's CoM Jacobian."""
    rdot_o, omega_o = body_velocity[:3], body_velocity[3:]
    cdot = rdot_o + skew(omega_o) @ (kin.com - kin.body_position)
    for name, limb in kin.limbs.items():
        cdot = cdot + limb.com_jacobian @ qdot[name]
    return cdot


def body_velocity_from_base(kin: BodyKinematics, base: str, qdot_base: np.ndarray,
                            base_velocity: np.ndarray) -> np.ndarray:
    """xdot_o = X_1 (xdot_1 - J_1 qdot_1), Eq. (22)."""
    limb = kin.limbs[base]
    X_1 = body_to_limb_transform(limb.end_position - kin.body_position)
    return X_1 @ (base_velocity - limb.jacobian @ qdot_base)


def _embedded_terms(kin: BodyKinematics, base: str, motions: dict):
    """The sums of Eq. (26) and (27) over the embedded limbs, with their pieces.

    Returns (offset, gain, pieces) such that the CoM velocity contributed by the other
    limbs is `offset + gain @ (xdot_1 - J_1 qdot_1)`, i.e. for limb i with an end-point
    task, J_ci J_i^-1 xdot_i - J_ci J_i^-1 X_i1 (xdot_1 - J_1 qdot_1) (Eq. 19 under J_ci),
    and for a joint-space motion, J_ci qdot_i. `pieces` keeps J_i^-1 xdot_i and
    J_i^-1 X_i1 per task limb for Eq. (19) afterwards. For a redundant limb J_i^-1 is
    the damped pseudo-inverse and J_i^-1 xdot_i carries its null-space term.
    """
    r_1 = kin.limbs[base].end_position - kin.body_position
    offset = np.zeros(3)
    gain = np.zeros((3, 6))
    pieces = {}
    for name, motion in motions.items():
        limb = kin.limbs[name]
        if isinstance(motion, JointVelocity):
            offset += limb.com_jacobian @ motion.qdot
            continue
        if limb.jacobian is None:
            raise ValueError(f"{name} has an end-point motion but no Jacobian: include "
                             f"it in body_kinematics(..., jacobian_limbs)")
        r_i = limb.end_position - kin.body_position
        X_i1 = limb_to_limb_transform(r_1, r_i)
        # One factorisation of J_i serves both of its right-hand sides.
        rhs = np.column_stack([motion.end_velocity, X_i1])
        solved, null_term, damping = redundant_limb_solve(
            limb.jacobian, rhs, motion.null_space_velocity)
        task_part, coupling = solved[:, 0] + null_term, solved[:, 1:]
        pieces[name] = (task_part, coupling, damping)
        offset += limb.com_jacobian @ task_part
        gain -= limb.com_jacobian @ coupling
    return offset, gain, pieces


def _base_limb_problem(kin: BodyKinematics, base: str, motions: dict,
                       base_velocity: np.ndarray):
    """J_emc (Eq. 27), the embedded term of Eq. (26) and the pieces for Eq. (19)."""
    base_limb = kin.limbs[base]
    J_v1, J_w1 = base_limb.jacobian[:3], base_limb.jacobian[3:]
    r_c1 = kin.com - base_limb.end_position
    offset, gain, pieces = _embedded_terms(kin, base, motions)
    J_emc = -J_v1 + skew(r_c1) @ J_w1 + base_limb.com_jacobian - gain @ base_limb.jacobian
    embedded = (offset + gain @ base_velocity + base_velocity[:3]
                + skew(base_velocity[3:]) @ r_c1)  # np.cross costs ~10x more here
    return J_emc, embedded, pieces


def com_jacobian_with_embedded_motion(kin: BodyKinematics, base: str, motions: dict,
                                      base_velocity: np.ndarray | None = None
                                      ) -> tuple[np.ndarray, np.ndarray]:
    """J_emc (3 x n_1, Eq. 27) and the embedded term of Eq. (26), for a base limb.

    Returns (J_emc, embedded) with cdot = J_emc qdot_1 + embedded, i.e.
    cdot_emc = cdot - embedded. `embedded` holds the other limbs' motions and, for a
    base sole that moves (base_velocity = xdot_1 != 0), rdot_1 + omega_1 x r_c1 and the
    other limbs' share of xdot_1 (Eq. 23).
    """
    velocity = np.zeros(6) if base_velocity is None else base_velocity
    J_emc, embedded, _ = _base_limb_problem(kin, base, motions, velocity)
    return J_emc, embedded


def resolve(kin: BodyKinematics, base: str, com_velocity: np.ndarray,
            body_angular_velocity: np.ndarray, motions: dict,
            base_velocity: np.ndarray | None = None) -> Resolution:
    """Joint velocities of every limb from the CoM and body-center commands.

    Solves the square base-limb problem (NOTES.md): the three CoM rows of Eq. (25)
    stacked over the body center's angular velocity, omega_o = omega_1 - J_w1 qdot_1
    (Eq. 22), then every other limb from Eq. (19) (or its joint-space motion).
    `motions` maps each non-base limb to a LimbVelocity or a JointVelocity.
    """
    if base_velocity is None:
        base_velocity = np.zeros(6)
    base_limb = kin.limbs[base]
    J_emc, embedded, pieces = _base_limb_problem(kin, base, motions, base_velocity)
    A = np.vstack([J_emc, -base_limb.jacobian[3:]])
    b = np.concatenate([com_velocity - embedded, body_angular_velocity - base_velocity[3:]])
    qdot_base, base_damping = damped_solve(A, b)
    qdot = {base: qdot_base}
    damping = {base: base_damping}
    base_motion = base_velocity - base_limb.jacobian @ qdot_base  # xdot_1 - J_1 qdot_1
    for name, motion in motions.items():
        if isinstance(motion, JointVelocity):
            qdot[name] = np.asarray(motion.qdot, dtype=float)
            continue
        task_part, coupling, limb_damping = pieces[name]
        qdot[name] = task_part - coupling @ base_motion  # Eq. (19), erratum 1
        damping[name] = limb_damping
    body_velocity = body_velocity_from_base(kin, base, qdot_base, base_velocity)
    return Resolution(qdot=qdot, body_velocity=body_velocity, damping=damping)


# ----- The per-tick fast path ---------------------------------------------------------


def contiguous_index(indices) -> slice | np.ndarray:
    """A contiguous index array as a slice (a view, no copy), any other as itself."""
    indices = np.asarray(indices, dtype=int)
    if len(indices) and np.array_equal(indices, np.arange(indices[0], indices[-1] + 1)):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    return indices


