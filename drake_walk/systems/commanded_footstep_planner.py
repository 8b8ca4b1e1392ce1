"""The commanded footstep planner: footsteps, ZMP, CoM and swing feet from a walk command.

It stands in for the three fixed-plan planners (FootstepZmpPlanner, ComPlanner,
SwingFootPlanner) with the same output ports, so the rest of the walking diagram is
unchanged. Its state is an online walk (`drake_walk.gait.online_walk`): the footsteps
ahead are remade at every liftoff from the command and the ZMP/CoM plan is replanned
exactly from the planned CoM state. On known terrain (a `KnownTerrain`) every landing is
put on the surface under it and the CoM plan follows the heights ahead.
"""

import logging

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import Side
from drake_walk.gait.online_footsteps import StepLimits
from drake_walk.gait.online_walk import (
    KnownTerrain,
    OnlineWalkState,
    advance_walk,
    footsteps_from_rows,
    initial_walk_state,
    is_standing,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.systems.swing_foot_planner import sole_pose, sole_velocity

_log = logging.getLogger("drake_walk")


class CommandedFootstepPlanner(LeafSystem):
    """Footsteps kept a few steps ahead of the robot from a walk command, with their
    exact ZMP/CoM plan (paper Eq. 1-13, replanned at each liftoff) and swing feet.

    The command is clipped to the robot's limits (`StepLimits`); a clipped command is
    reported on `walk_command_applied` and in a warning. A zero command brings the
    robot to a standing stop within two steps. `set_footsteps_ahead` replaces the
    command's footsteps by a list from a script.

    .. pydrake_system::

        name: CommandedFootstepPlanner
        input_ports:
        - walk_command                 # forward [m/s], lateral [m/s], yaw rate [rad/s]
        output_ports:
        - zmp_desired                  # [m], (x, y) on the ground, world
        - support_phase                # 0 double support, 1 left foot, 2 right foot
        - com_desired                  # [m], (x, y, z) in world
        - com_velocity_desired         # [m/s]
        - com_acceleration_desired     # [m/s^2]
        - left_sole_pose_desired       # RigidTransform, sole frame in world
        - left_sole_velocity_desired   # [rad/s, m/s], (omega; v) in world
        - right_sole_pose_desired
        - right_sole_velocity_desired
        - body_orientation_desired     # [rad], roll, pitch, yaw of the body center
        - walk_command_applied         # the command after clipping to the limits
        - reference_pose               # [m, m, rad], the integrated command R(t)
        - committed_footstep           # side, x, y, yaw, touchdown time of the last
                                       # landing decided (NaN before the first)
        - replan_status                # replans accepted, refused, largest CoM jump
                                       # [m, m/s], largest ZMP offset in the sole [m]
    """

    def __init__(self, gait: GaitParameters, limits: StepLimits, control_period: float,
                 step_height: float, initial_left=None, initial_right=None,
                 preview_steps: int = 2, final_standing_time: float = 1.0,
                 terrain: KnownTerrain | None = None):
        super().__init__()
        gait.validate()
        A = gait.half_step_width
        left = tuple(initial_left) if initial_left is not None else (0.0, A, 0.0)
        right = tuple(initial_right) if initial_right is not None else (0.0, -A, 0.0)
        self._gait, self._limits = gait, limits
        self._dt = float(control_period)
        self._preview = int(preview_steps)
        initial = initial_walk_state(left, right, gait, step_height, final_standing_time,
                                     terrain)
        self.initial_state = initial
        self._state_index = self.DeclareAbstractState(AbstractValue.Make(initial))
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._dt, 0.0, self._update)
        self._command_port = self.DeclareVectorInputPort("walk_command", 3)

        state_ticket = self.abstract_state_ticket(self._state_index)
        # One evaluation of the plan and both feet per (time, state).
        self._sample = self.DeclareCacheEntry(
            description="plan and feet at the current time",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(object()),
                calc=lambda context, value: value.set_value(self._evaluate(context))),
            prerequisites_of_calc={self.time_ticket(), state_ticket})
        depends = {self._sample.ticket()}

        def vector(name, size, pick):
            self.DeclareVectorOutputPort(
                name, size,
                lambda context, output: output.SetFromVector(pick(
                    self._sample.Eval(context))),
                prerequisites_of_calc=depends)

        vector("zmp_desired", 2, lambda s: s[0].zmp)
        vector("support_phase", 1, lambda s: [float(s[0].support_phase)])
        vector("com_desired", 3, lambda s: s[0].com)
        vector("com_velocity_desired", 3, lambda s: s[0].com_velocity)
        vector("com_acceleration_desired", 3, lambda s: s[0].com_acceleration)
        for side in (Side.LEFT, Side.RIGHT):
            prefix = side.name.lower()
            self.DeclareAbstractOutputPort(
                f"{prefix}_sole_pose_desired",
                lambda: AbstractValue.Make(RigidTransform()),
                lambda context, output, side=side: output.set_value(
                    sole_pose(self._sample.Eval(context)[1][side])),
                prerequisites_of_calc=depends)
            vector(f"{prefix}_sole_velocity_desired", 6,
                   lambda s, side=side: sole_velocity(s[1][side]))
        vector("body_orientation_desired", 3,
               lambda s: [0.0, 0.0, 0.5 * (s[1][0].yaw + s[1][1].yaw)])
        self.DeclareVectorOutputPort(
            "walk_command_applied", 3,
            lambda context, output: output.SetFromVector(self._clipped(context)),
            prerequisites_of_calc={self._command_port.ticket()})
        self.DeclareVectorOutputPort(
            "reference_pose", 3,
            lambda context, output: output.SetFromVector(self._state(context).reference),
            prerequisites_of_calc={state_ticket})
        self.DeclareVectorOutputPort(
            "committed_footstep", 5,
            lambda context, output: output.SetFromVector(
                self._state(context).committed or np.full(5, np.nan)),
            prerequisites_of_calc={state_ticket})
        self.DeclareVectorOutputPort(
            "replan_status", 4,
            lambda context, output: output.SetFromVector(_status(self._state(context))),
            prerequisites_of_calc={state_ticket})

    @property
    def limits(self) -> StepLimits:
        return self._limits

    def _state(self, context) -> OnlineWalkState:
        return context.get_abstract_state(self._state_index).get_value()

    def walk_state(self, context) -> OnlineWalkState:
        """The online walk in `context` (this system's context)."""
        return self._state(context)

    def _clipped(self, context) -> np.ndarray:
        return self._limits.clip(self._command_port.Eval(context), self._gait.step_period)

    def _evaluate(self, context):
        piece = self._state(context).piece
        t = context.get_time()
        return piece.plan.sample(t), [swing.state_at(t) for swing in piece.swings]

    def _update(self, context, state):
        raw = np.asarray(self._command_port.Eval(context), dtype=float)
        command = self._limits.clip(raw, self._gait.step_period)
        walk = self._state(context)
        clipped = not np.array_equal(command, raw)
        raw_key = tuple(map(repr, raw.tolist())) if clipped else ()  # NaN-safe
        if clipped and raw_key != walk.clipping:  # once per clipped command
            low, high = self._limits.command_bounds(self._gait.step_period)
            _log.warning(
                "walk_command (%s) at t = %.3f s clipped to (%s): the limits are forward "
                "[%.3g, %.3g] m/s, lateral [%.3g, %.3g] m/s, yaw rate [%.3g, %.3g] rad/s",
                ", ".join(f"{v:g}" for v in raw), context.get_time(),
                ", ".join(f"{v:g}" for v in command), low[0], high[0], low[1], high[1],
                low[2], high[2])
        new = advance_walk(walk, context.get_time(), self._dt, command, self._gait,
                           self._limits, self._preview)
        if clipped or walk.clipping:
            new = new.with_clipping(raw_key, walk.clipped_ticks + int(clipped))
        state.get_mutable_abstract_state(self._state_index).set_value(new)

    def set_footsteps_ahead(self, context, rows) -> None:
        """Replaces the footsteps ahead by `rows` ((side, x, y, yaw), side 'left'/0 or
        'right'/1, alternating), from the next liftoff on (or now, if standing); the
        command takes over again after the last one. The first must be the foot that
        lifts off next when walking. `context` is this system's (mutable) context."""
        steps = footsteps_from_rows(rows)
        walk = self._state(context)
        piece = walk.piece
        if steps and not is_standing(piece, context.get_time()) \
                and piece.next_replan_time is not None:
            swing = piece.footsteps.steps[piece.next_step].side
            if steps[0].side != swing:
                raise InputError(f"footsteps[0].side = {steps[0].side.name}: the "
                                 f"{swing.name} foot lifts off next")
        context.get_mutable_abstract_state(self._state_index).set_value(
            walk.with_queue(steps))


def _status(walk: OnlineWalkState) -> list[float]:
    return [float(walk.replans), float(walk.rejected), walk.max_jump,
            walk.max_zmp_offset]

