"""The resolver's per-tick fast path: Eq. 14-27 for a planted base leg.

A specialisation of drake_walk.kinematics.com_jacobian.resolve for the case the walking
and dancing diagrams run every control tick, held to the general path at 1e-12 by tests.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from drake_walk.kinematics.com_jacobian import (
    DRAKE_TO_PAPER_ROWS,
    contiguous_index,
    damped_inverse,
)


def _skew_block_indices(row: int) -> list[int]:
    """Flat indices (6 columns a row) of the off-diagonal entries of the 3 x 3 block at
    (row, 3), in the order of `_skew_values`."""
    return [6 * row + 4, 6 * row + 5, 6 * row + 9, 6 * row + 11, 6 * row + 15,
            6 * row + 16]


def _skew_values(x: float, y: float, z: float) -> list[float]:
    """The off-diagonal entries of [(x, y, z) x], row by row."""
    return [-z, y, z, -x, -y, x]


class PlantedLegResolver:
    """body_kinematics + resolve for the case the walking and dancing diagrams run.

    The base limb (1) is a leg whose sole is planted (xdot_1 = 0), the other leg (2)
    carries an end-point motion xdot_2 (LimbVelocity) and both arms move in joint space
    (JointVelocity): the equations of `resolve` (Eq. 19, 22, 24-27 and the stacked base
    problem of NOTES.md), specialised so that a tick makes only the Drake calls the
    method needs (the whole-body CoM Jacobian once, its columns per limb; the legs'
    end-frame Jacobians; the CoM, the body center's and the soles' poses) and runs its
    algebra, two 6 x 6 damped solves, in a few numpy calls on preallocated arrays.
    `resolve` stays the general path and the referee: tests check that both agree to
    1e-12, damped or not.

    The joints of no limb (waist, neck) stay where they are: their rates are zero.

    Use: SetPositions on `context`, `update(context)`, then `resolve(...)`. After
    `update`, the snapshot is public: `com` (c), `body_position` (r_o),
    `body_rotation` (R_o), `com_jacobian` (3 x nv, Drake's v), and per leg in the
    robot's leg order `leg_jacobian` (J_i, 6 x 6, [v; omega] rows), `sole_pose`
    (RigidTransform), `sole_position(k)` and `sole_rotation(k)`.
    """

    def __init__(self, robot, hand_task_arm: int | None = None,
                 embed_arm_motion: bool = True):
        """`robot`: Robot handles (drake_walk.robots) on a plant of its own. Its legs
        must be 6-DOF (a square J_i of Eq. 19); its arms may have any number of joints
        (they move in joint space). `hand_task_arm` (an index into robot.arms): that
        arm's hand carries an end-point motion instead (Eq. 19 by the damped pseudo-
        inverse, a null-space pull for a redundant arm; see `resolve`).
        `embed_arm_motion` False leaves the joint-space arms' share of cdot out of
        Eq. (26) (the arms move, the legs do not compensate them)."""
        plant = robot.plant
        self._plant = plant
        self._embed_arms = bool(embed_arm_motion)
        self._world = plant.world_frame()
        self._body_center = robot.body_center()
        self._leg_names = tuple(leg.name for leg in robot.legs)
        for leg in robot.legs:
            if len(leg.v_indices) != 6:
                raise ValueError(f"PlantedLegResolver: leg '{leg.name}' has "
                                 f"{len(leg.v_indices)} joints; Eq. (19) needs 6")
        self._sole_frames = robot.sole_frames()
        self._leg_v = [contiguous_index(leg.v_indices) for leg in robot.legs]
        self._arm_v = contiguous_index(robot.arm_v_indices())  # arm after arm
        self._held_v = robot.held_v_indices()
        self._floating_v = contiguous_index(robot.floating_v_indices())  # [omega; v]
        # The mass matrix's rows of the floating base's translational velocity (in
        # world) hold the linear momentum's Jacobian, M_tot J_c.
        translational = robot.floating_v_indices()[3:]
        self._momentum_rows = slice(int(translational[0]), int(translational[-1]) + 1)
        self._nv = plant.num_velocities()
        self._origin = np.zeros(3)
        # The snapshot (filled by `update`).
        self.leg_jacobian = [np.zeros((6, 6)), np.zeros((6, 6))]
        self._leg_rows = [  # J_i's rows and columns out of Drake's 6 x nv
            (DRAKE_TO_PAPER_ROWS, columns) if isinstance(columns, slice)
            else np.ix_(DRAKE_TO_PAPER_ROWS, columns) for columns in self._leg_v]
        self.sole_pose = [None, None]
        self._sole_matrix = [np.zeros((3, 4)), np.zeros((3, 4))]  # [R | p] of each sole
        self._body_matrix = np.zeros((3, 4))
        self.com = np.zeros(3)
        self.com_jacobian = np.zeros((3, self._nv))
        # `resolve`'s work arrays. W stacks, row blocks of 6 columns (twists [v; omega]):
        #   0-2   Z = Y_1 + J_c2 G_2 X_21, so that J_emc = J_c1 + Z J_1 (Eq. 27), with
        #         Y_1 = [-I, [r_c1 x]], r_c1 = c - r_1, the base leg's own terms
        #   3-5   [0, -I]: omega_o = omega_1 - J_w1 qdot_1 with omega_1 = 0 (Eq. 22)
        #   6-11  X_21 = [I, [r_21 x]; 0, I], r_21 = r_1 - r_2 (Eq. 20)
        #   12-17 -X_1 = -[I, [r_1 x]; 0, I] (Eq. 16, 22), rows in Drake's [omega; v]
        # so that W J_1 holds A (rows 0-5, but J_c1), X_21 J_1 and -X_1 J_1 (6-17).
        # Each tick rewrites Y_1 and the skew blocks; the other entries stay.
        W = np.zeros((18, 6))
        W[3:6, 3:] = -np.eye(3)
        W[6:12] = np.eye(6)
        W[12:15, 3:] = -np.eye(3)
        W[15:18, :3] = -np.eye(3)
        self._W, self._W_flat = W, W.reshape(-1)
        self._Z, self._X_21 = W[0:3], W[6:12]
        self._W_tick_indices = np.array(  # Y_1 whole, then the skew blocks
            list(range(18)) + _skew_block_indices(6) + _skew_block_indices(15))
        self._WJ = np.zeros((18, 6))
        self._A, self._A_com, self._WJ_rest = self._WJ[0:6], self._WJ[0:3], self._WJ[6:]
        self._b = np.zeros(6)
        self._b_com, self._b_body = self._b[:3], self._b[3:]
        self.damping = {}  # lambda of each solve of the last `resolve`, per limb
        # The hand task: the arm's columns among the arms' (arm_qdot) and in v.
        self._hand = None
        if hand_task_arm is not None:
            arm = robot.arms[hand_task_arm]
            start = sum(len(a.v_indices) for a in robot.arms[:hand_task_arm])
            self._hand = (arm.name, robot.end_frame(arm.name),
                          np.arange(start, start + len(arm.v_indices)),
                          contiguous_index(arm.v_indices))
        self.hand_jacobian = None  # J of the hand task's arm, [v; omega] rows
        self.hand_pose = None  # RigidTransform of its hand frame, in world
        self._hand_term = None  # (J_ca G_a, X_a1) for the tick being resolved

    @property
    def body_position(self) -> np.ndarray:
        return self._body_matrix[:, 3]

    @property
    def body_rotation(self) -> np.ndarray:
        return self._body_matrix[:, :3]

    def sole_position(self, k: int) -> np.ndarray:
        return self._sole_matrix[k][:, 3]

    def sole_rotation(self, k: int) -> np.ndarray:
        return self._sole_matrix[k][:, :3]

    def update(self, context) -> None:
        """The kinematics snapshot at the configuration held in `context`."""
        plant, world, kV = self._plant, self._world, JacobianWrtVariable.kV
        # J_c from the mass matrix's linear-momentum rows (over their diagonal, the
        # total mass): Drake's composite-body mass matrix costs a third of its CoM
        # Jacobian, which walks every body's path (5 against 17 us on the humanoid).
        momentum = plant.CalcMassMatrix(context)[self._momentum_rows]
        self.com_jacobian = momentum / momentum[0, self._momentum_rows.start]
        for k, frame in enumerate(self._sole_frames):
            # Drake's 6 x nv [omega; v], reordered to the paper's [v; omega] (J_i).
            self.leg_jacobian[k] = plant.CalcJacobianSpatialVelocity(
                context, kV, frame, self._origin, world, world)[self._leg_rows[k]]
            pose = frame.CalcPoseInWorld(context)
            self.sole_pose[k], self._sole_matrix[k] = pose, pose.GetAsMatrix34()
        self._body_matrix = self._body_center.EvalPoseInWorld(context).GetAsMatrix34()
        self.com = plant.CalcCenterOfMassPositionInWorld(context)
        if self._hand is not None:
            _, frame, _, columns = self._hand
            J = plant.CalcJacobianSpatialVelocity(context, kV, frame, self._origin,
                                                  world, world)
            self.hand_jacobian = J[DRAKE_TO_PAPER_ROWS][:, columns]
            self.hand_pose = frame.CalcPoseInWorld(context)

    def resolve(self, base: str, com_velocity: np.ndarray,
                body_angular_velocity: np.ndarray, other_leg_velocity: np.ndarray,
                arm_qdot: np.ndarray, v: np.ndarray | None = None,
                hand_velocity: np.ndarray | None = None) -> np.ndarray:
        """Drake's generalized velocity v (nv) from the commands, as `resolve` gives it.

        `base` is the planted leg's name; `other_leg_velocity` the other sole's world
        [v; omega] (xdot_2); `arm_qdot` the arms' joint rates (arm after arm).
        With a hand task, `hand_velocity` is its hand's world [v; omega] and the task
        arm's entries of `arm_qdot` are its null-space pull (resolve's
        LimbVelocity(hand_velocity, null_space_velocity)).
        Written into `v` if given. The lambda of the solves lands in `damping`.
        """
        if self._hand is not None:
            return self._resolve_with_hand(base, com_velocity, body_angular_velocity,
                                           other_leg_velocity, arm_qdot, v,
                                           hand_velocity)
        return self._resolve_joint_arms(base, com_velocity, body_angular_velocity,
                                        other_leg_velocity, arm_qdot, v)

    def _resolve_joint_arms(self, base, com_velocity, body_angular_velocity,
                            other_leg_velocity, arm_qdot, v):
        b_1 = self._leg_names.index(base)
        J_1, J_2 = self.leg_jacobian[b_1], self.leg_jacobian[1 - b_1]
        J_c = self.com_jacobian

        # The offsets of Eq. (16), (20) and (27), into W (see __init__).
        (_, _, _, x_1), (_, _, _, y_1), (_, _, _, z_1) = self._sole_matrix[b_1].tolist()
        (_, _, _, x_2), (_, _, _, y_2), (_, _, _, z_2) = self._sole_matrix[
            1 - b_1].tolist()
        (_, _, _, x_o), (_, _, _, y_o), (_, _, _, z_o) = self._body_matrix.tolist()
        x, y, z = (c - p for c, p in zip(self.com.tolist(), (x_1, y_1, z_1)))  # r_c1
        self._W_flat[self._W_tick_indices] = (
            [-1.0, 0.0, 0.0, 0.0, -z, y, 0.0, -1.0, 0.0, z, 0.0, -x,  # Y_1
             0.0, 0.0, -1.0, -y, x, 0.0]
            + _skew_values(x_1 - x_2, y_1 - y_2, z_1 - z_2)  # [r_21 x] in X_21
            + _skew_values(x_o - x_1, y_o - y_1, z_o - z_1))  # -[r_1 x] in -X_1

        # (ndarray.dot: the same product as @, at half its call overhead at 6 x 6.)
        # The other leg, Eq. (19): qdot_2 = G_2 (xdot_2 - X_21 (xdot_1 - J_1 qdot_1)),
        # G_2 = J_2^-1 (damped near singularity). Its share of cdot, J_c2 qdot_2 (Eq.
        # 26): offset J_c2 G_2 xdot_2, gain -J_c2 G_2 X_21 on xdot_1 - J_1 qdot_1.
        G_2, damping_2 = damped_inverse(J_2)
        M = J_c[:, self._leg_v[1 - b_1]].dot(G_2)  # J_c2 G_2
        # J_emc = -J_v1 + [r_c1 x] J_w1 + J_c1 - gain J_1 (Eq. 27) = J_c1 + Z J_1; with
        # -J_w1 stacked under it (NOTES.md), A = J_c1 (rows 0-2) + W[0:6] J_1.
        self._Z += M.dot(self._X_21)
        if self._hand_term is not None:  # a hand task's coupling (_resolve_with_hand)
            M_a, X_a1 = self._hand_term
            self._Z += M_a.dot(X_a1)
            self._hand_term = None
        np.dot(self._W, J_1, out=self._WJ)
        self._A_com += J_c[:, self._leg_v[b_1]]
        # cdot_emc = cdot - embedded (Eq. 24): the other leg's and the arms' shares;
        # under it the body center's angular velocity (omega_1 = 0).
        np.subtract(com_velocity, M.dot(other_leg_velocity), out=self._b_com)
        if self._embed_arms:
            self._b_com -= J_c[:, self._arm_v].dot(arm_qdot)
        self._b_body[:] = body_angular_velocity
        G_A, damping_1 = damped_inverse(self._A)
        qdot_1 = G_A.dot(self._b)

        # X_21 J_1 qdot_1 = -X_21 (xdot_1 - J_1 qdot_1) and -X_1 J_1 qdot_1 = xdot_o
        # (Eq. 22), the body center's [omega_o; rdot_o] in Drake's order.
        moved = self._WJ_rest.dot(qdot_1)
        if v is None:
            v = np.empty(self._nv)
        v[self._floating_v] = moved[6:]
        v[self._leg_v[b_1]] = qdot_1
        v[self._leg_v[1 - b_1]] = G_2.dot(other_leg_velocity + moved[:6])  # Eq. (19)
        v[self._arm_v] = arm_qdot
        v[self._held_v] = 0.0
        self.damping = {base: damping_1, self._leg_names[1 - b_1]: damping_2}
        return v

    def _resolve_with_hand(self, base, com_velocity, body_angular_velocity,
                           other_leg_velocity, arm_qdot, v, hand_velocity):
        """`resolve` with one arm's hand as an end-point motion (Eq. 19, 26, 27 with a
        third embedded task limb): its J_ci G_a X_a1 joins the other leg's in J_emc,
        its J_ci (G_a xdot_a + N_a z) in the embedded term. Not the per-tick fast form
        of the walk (a dance with a hand task runs it)."""
        name, _, arm_columns, arm_v = self._hand
        J_a = self.hand_jacobian
        r_a = self.hand_pose.translation()
        b_1 = self._leg_names.index(base)
        r_1 = self.sole_position(b_1)
        X_a1 = np.eye(6)
        (x, y, z) = (r_1 - r_a).tolist()
        X_a1[:3, 3:] = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
        # G_a: the damped pseudo-inverse; N_a z: the null-space pull.
        G_a, damping_a = damped_inverse(J_a)
        pull = np.asarray(arm_qdot, dtype=float)[arm_columns]
        null_term = pull - G_a.dot(J_a.dot(pull)) if J_a.shape[1] > 6 else 0.0 * pull
        J_ca = self.com_jacobian[:, arm_v]
        M_a = J_ca.dot(G_a)
        joint_arms = np.array(arm_qdot, dtype=float)
        joint_arms[arm_columns] = 0.0  # the task arm is not a joint-space motion
        # The hand's share of cdot enters as the other leg's does: shift the CoM
        # command by it and add its coupling to the base problem through Z (W's rows
        # 0-2), which `resolve` rewrites each tick before using it.
        self._hand_term = (M_a, X_a1)
        shifted = np.asarray(com_velocity, dtype=float) - M_a.dot(hand_velocity) \
            - J_ca.dot(null_term)
        v = self._resolve_joint_arms(base, shifted, body_angular_velocity,
                                     other_leg_velocity, joint_arms, v)
        # Eq. (19) for the hand: qdot_a = G_a (xdot_a + X_a1 J_1 qdot_1) + N_a z.
        qdot_1 = v[self._leg_v[b_1]]
        v[arm_v] = G_a.dot(hand_velocity + X_a1.dot(self.leg_jacobian[b_1].dot(qdot_1))) \
            + null_term
        self.damping[name] = damping_a
        return v
