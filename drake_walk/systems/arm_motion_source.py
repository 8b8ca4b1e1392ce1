"""The ArmMotionSource system: a walk's arm joint references (waves, body-frame hand
tasks, arm swing), and the WorldHandSource of a world-frame hand task."""

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem

from drake_walk.dance.arm_swing import foot_lead, swing_offsets
from drake_walk.dance.arm_waves import ArmJointWave, ArmLayout, arm_motion, envelope
from drake_walk.dance.hand_ik import arm_rates, pose_error
from drake_walk.kinematics.com_jacobian import DRAKE_TO_PAPER_ROWS

# The closed-loop gains of the arms' differential inverse kinematics [1/s]: the hand's
# pose error, and the null-space pull of a redundant arm to its nominal posture. At a
# 5 ms control period the pose error shrinks by a quarter a tick.
HAND_ERROR_GAIN = 50.0
NULL_SPACE_GAIN = 5.0


@dataclass(frozen=True)
class BodyHandTask:
    """One arm's hand task in the body center's frame, resolved in joint space.

    `offset` [m] (body frame) is added to the nominal hand position with the
    envelope; with `swing_side` (+1 an arm on the left, -1 on the right) the hand
    swings fore and aft against the opposite foot instead, and only its fore-aft
    position is held (the rest is left to the null-space pull)."""

    arm: int  # index into robot.arms
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    swing_side: float = 0.0


class ArmMotionSource(LeafSystem):
    """The arms' joint references of a walk with embedded arm motion.

    The wave arms follow the waves (drake_walk.dance.arm_waves) with the envelope of
    `timing` (start_time, duration, ramp_time); each arm of a BodyHandTask is moved by
    differential inverse kinematics (drake_walk.dance.hand_ik) toward its hand's pose
    in the body center's frame: the nominal one plus the task's offset (carrying), or
    plus the swing offset against the opposite foot's lead (drake_walk.dance.arm_swing,
    read from the planned soles). That pose depends on the arm's joints only, so the
    task is exact in joint space and the resolver embeds it as any joint motion (Eq.
    24-26). Each update writes the references of the next tick, so the resolver reads
    those of its own tick.

    .. pydrake_system::

        name: ArmMotionSource
        input_ports:
        - left_sole_pose_desired        # (with swing) RigidTransform, world
        - left_sole_velocity_desired    # (with swing) [rad/s, m/s], (omega; v)
        - right_sole_pose_desired       # (with swing)
        - right_sole_velocity_desired   # (with swing)
        - body_orientation_desired      # (with swing) [rad], roll, pitch, yaw
        output_ports:
        - arm_positions_desired         # [rad], arm after arm (robot.arm_q_indices)
        - arm_velocities_desired        # [rad/s], the same joints
        - hand_positions_desired        # [m], each task hand's position, body frame
                                        # (of a swinging hand, x is what is held)
    """

    def __init__(self, robot, initial_q: np.ndarray, control_period: float, timing,
                 waves: list[ArmJointWave], layout: ArmLayout,
                 hand_tasks: list[BodyHandTask], swing_gain: float = 0.0):
        """`robot` (drake_walk.robots.Robot) on a plant of its own; `initial_q` its
        nominal configuration; `layout` the arm layout of the waves (an arm with a
        hand task has zero signs there: it takes no wave); `swing_gain` [m/m]."""
        super().__init__()
        layout.check_waves(waves, "walk.arm_motion.waves")
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._plant.SetPositions(self._context, initial_q)
        self._dt = float(control_period)
        self._timing, self._waves, self._layout = timing, list(waves), layout
        self._arm_q = robot.arm_q_indices()
        self._nominal = np.asarray(initial_q, dtype=float)[self._arm_q]
        self._body_frame = robot.body_center_frame()
        self._swing_gain = float(swing_gain)
        starts = np.cumsum([0] + [len(arm.q_indices) for arm in robot.arms])
        self._tasks = []
        for task in hand_tasks:
            arm = robot.arms[task.arm]
            frame = robot.end_frame(arm.name)
            X_BH = self._plant.CalcRelativeTransform(self._context, self._body_frame,
                                                     frame)
            self._tasks.append((task, frame, slice(starts[task.arm],
                                                   starts[task.arm + 1]),
                                arm.q_indices, arm.v_indices, X_BH))
        self.hand_task_count = len(self._tasks)
        # Each hand_positions_desired entry's arm (index into robot.arms) and kind.
        self.hand_task_arms = [task.arm for task in hand_tasks]
        self.hand_task_swings = [task.swing_side != 0 for task in hand_tasks]
        # The WorldHandSource, when the builder adds a world-frame hand.
        self.world_hand = None
        self._positions_index = self.DeclareDiscreteState(self._nominal.copy())
        self._velocities_index = self.DeclareDiscreteState(len(self._nominal))
        self._hands_index = self.DeclareDiscreteState(
            np.concatenate([X.translation() for *_, X in self._tasks])
            if self._tasks else np.zeros(0))
        self.DeclarePeriodicDiscreteUpdateEvent(self._dt, 0.0, self._update)
        self._swings = self._swing_gain > 0 and any(
            task.swing_side != 0 for task in hand_tasks)
        if self._swings:
            self._sole_pose_ports = [self.DeclareAbstractInputPort(
                f"{side}_sole_pose_desired", AbstractValue.Make(RigidTransform()))
                for side in ("left", "right")]
            self._sole_velocity_ports = [self.DeclareVectorInputPort(
                f"{side}_sole_velocity_desired", 6) for side in ("left", "right")]
            self._rpy_port = self.DeclareVectorInputPort("body_orientation_desired", 3)
        self.DeclareStateOutputPort("arm_positions_desired", self._positions_index)
        self.DeclareStateOutputPort("arm_velocities_desired", self._velocities_index)
        self.DeclareStateOutputPort("hand_positions_desired", self._hands_index)

    def _lead(self, context) -> tuple[float, float]:
        """The left foot's planned lead [m] and its rate, one tick ahead."""
        (p_left, p_right) = (port.Eval(context).translation()
                             for port in self._sole_pose_ports)
        (v_left, v_right) = (port.Eval(context)[3:] for port in self._sole_velocity_ports)
        lead, rate = foot_lead(p_left, p_right, v_left, v_right,
                               self._rpy_port.Eval(context)[2])
        return lead + self._dt * rate, rate

    def _update(self, context, discrete_state):
        t_next = context.get_time() + self._dt
        positions, velocities = arm_motion(self._timing, self._waves, self._layout,
                                           self._nominal, np.array([t_next]))
        positions, velocities = positions[0], velocities[0]
        hands = []
        if self._tasks:
            q_arms = context.get_discrete_state(self._positions_index).value()
            q = self._plant.GetPositions(self._context)
            q[self._arm_q] = q_arms
            self._plant.SetPositions(self._context, q)
            s, ds = envelope(np.array([t_next - self._timing.start_time]),
                             self._timing.duration, self._timing.ramp_time)
            lead = self._lead(context) if self._swings else (0.0, 0.0)
            for task, frame, columns, _, v_indices, X_BH0 in self._tasks:
                if task.swing_side != 0:
                    (dx,), (dx_rate,) = swing_offsets(*lead, self._swing_gain,
                                                      [task.swing_side])
                    # Only the fore-aft position is held: the hand rises on its
                    # arc as a hanging arm swings (held level, the elbow would
                    # stretch to its singularity).
                    offset, rate, rows = np.array([dx, 0, 0]), np.array(
                        [dx_rate, 0, 0]), slice(0, 1)
                else:
                    offset = s[0] * np.asarray(task.offset)
                    rate, rows = ds[0] * np.asarray(task.offset), slice(0, 6)
                p_desired = X_BH0.translation() + offset
                X_BH = self._plant.CalcRelativeTransform(self._context,
                                                         self._body_frame, frame)
                J = self._plant.CalcJacobianSpatialVelocity(
                    self._context, JacobianWrtVariable.kV, frame, np.zeros(3),
                    self._body_frame, self._body_frame)[DRAKE_TO_PAPER_ROWS][:, v_indices]
                error = pose_error(X_BH0.rotation().matrix(), p_desired,
                                   X_BH.rotation().matrix(), X_BH.translation())
                qdot, _ = arm_rates(J[rows], np.r_[rate, np.zeros(3)][rows],
                                    error[rows], HAND_ERROR_GAIN, q_arms[columns],
                                    self._nominal[columns], NULL_SPACE_GAIN)
                positions[columns] = q_arms[columns] + self._dt * qdot
                velocities[columns] = qdot
                hands.append(p_desired)
        discrete_state.set_value(self._positions_index, positions)
        discrete_state.set_value(self._velocities_index, velocities)
        if hands:
            discrete_state.set_value(self._hands_index, np.concatenate(hands))


class WorldHandSource(LeafSystem):
    """A world-frame hand task of a walk: the hand keeps its nominal world orientation
    and rides the planned CoM, shifted by `offset` [m] (world) with the envelope of
    `timing`. The resolver embeds it as an end-point motion (Eq. 19 with its coupling
    to the base limb).

    .. pydrake_system::

        name: WorldHandSource
        input_ports:
        - com_desired             # [m], the planned CoM
        - com_velocity_desired    # [m/s]
        output_ports:
        - hand_pose_desired       # RigidTransform, in world
        - hand_velocity_desired   # [rad/s, m/s], (omega; v) in world
        - hand_position_desired   # [m], the pose's position (for the log)
    """

    def __init__(self, nominal_pose: RigidTransform, initial_com: np.ndarray,
                 offset, timing):
        super().__init__()
        self._nominal = RigidTransform(nominal_pose)
        self._initial_com = np.asarray(initial_com, dtype=float)
        self._offset = np.asarray(offset, dtype=float)
        self._timing = timing
        self._com_port = self.DeclareVectorInputPort("com_desired", 3)
        self._com_velocity_port = self.DeclareVectorInputPort("com_velocity_desired", 3)
        self.DeclareAbstractOutputPort(
            "hand_pose_desired", lambda: AbstractValue.Make(RigidTransform()),
            self._calc_pose)
        self.DeclareVectorOutputPort("hand_velocity_desired", 6, self._calc_velocity)
        self.DeclareVectorOutputPort(
            "hand_position_desired", 3,
            lambda context, output: output.SetFromVector(self._position(context)))

    def _envelope(self, context):
        s, ds = envelope(np.array([context.get_time() - self._timing.start_time]),
                         self._timing.duration, self._timing.ramp_time)
        return s[0], ds[0]

    def _position(self, context) -> np.ndarray:
        s, _ = self._envelope(context)
        return (self._nominal.translation() + self._com_port.Eval(context)
                - self._initial_com + s * self._offset)

    def _calc_pose(self, context, output):
        output.set_value(RigidTransform(self._nominal.rotation(), self._position(context)))

    def _calc_velocity(self, context, output):
        _, ds = self._envelope(context)
        output.SetFromVector(np.concatenate(
            [np.zeros(3), self._com_velocity_port.Eval(context) + ds * self._offset]))
