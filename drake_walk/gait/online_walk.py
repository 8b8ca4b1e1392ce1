"""An online walk: footsteps made as the command changes, each change replanned exactly.

The walk is a sequence of pieces. A piece is a footstep plan with absolute times, its
exact ZMP/CoM plan and the swing trajectories of both feet; it ends at rest over the
final feet. Pieces change only at liftoffs (the start of a single support), when the
landing of the foot that lifts off is decided and the preview ahead is remade:

- standing (the last piece is at rest) and a command that moves, or a footstep list:
  `start_walk` makes a plan from rest (`plan_zmp_and_com`: initial stand until now,
  start shift, steps, stop), continuous since both are at rest over the same feet;
- at each liftoff of the current piece, `replan_walk` makes the footsteps from the
  command (or the list) and replans the ZMP/CoM from the old plan's CoM state at that
  time (`replanning.replan_zmp_and_com`, the ZMP offset inside the support sole as the
  freedom). The new piece is kept if the offset keeps the ZMP inside the sole and the
  CoM does not jump; otherwise the old piece goes on (it too ends at rest).

With a zero command, the foot that lifts off lands at the reference and the other one
closes beside it: the robot stands still within two steps, then stays at rest.

On known terrain (a `KnownTerrain`), every plan's footsteps are put on the surface
under them by the terrain's `place` (moved off edges, at the surface's height and
tilt, their swings checked against the edges), and the replan follows the heights
ahead (replanning, "Height"). A landing that `place` refuses is never walked: a
replan keeps the old piece, which stops at rest; a start from rest is retried after
half a step period. Footsteps given with a height or a tilt of their own are refused
with an InputError: the terrain decides where a sole rests.
"""

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.com_plan import ZmpComPlan, plan_zmp_and_com
from drake_walk.gait.footsteps import FLAT, Footstep, FootstepPlan, Side
from drake_walk.gait.online_footsteps import (
    StepLimits,
    first_swing_for,
    foot_on_path,
    steps_ahead,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.gait.replanning import continuity_jump, replan_zmp_and_com, zmp_in_sole
from drake_walk.gait.swing import DEFAULT_STEP_HEIGHT, SwingFootTrajectory

# A ZMP offset must leave this much of the sole around it [m].
ZMP_SOLE_MARGIN = 0.02
# The largest CoM jump [m, m/s] a replan may make (round-off is ~1e-16).
MAX_CONTINUITY_JUMP = 1e-9


@dataclass(frozen=True)
class KnownTerrain:
    """What an online walk needs of the terrain it knows: `place` puts a plan's
    footsteps on the surfaces under them (raising InputError where it cannot), and the
    swing soles' size [m] shapes the swings over raised edges."""

    place: Callable[[FootstepPlan], FootstepPlan]
    sole_length: float
    sole_width: float


# A start from rest that the terrain refused is tried again after this fraction of a
# step period (not at every control tick: placing footsteps costs milliseconds).
START_RETRY_PERIODS = 0.5


@dataclass(frozen=True)
class WalkPiece:
    """A footstep plan with absolute times, its ZMP/CoM plan and swing trajectories."""

    footsteps: FootstepPlan
    plan: ZmpComPlan
    swings: tuple  # SwingFootTrajectory (left, right)
    next_step: int  # index of the next step whose liftoff is a replan

    @property
    def next_replan_time(self) -> float | None:
        steps = self.footsteps.steps
        return steps[self.next_step].liftoff_time if self.next_step < len(steps) else None

    @property
    def rest_time(self) -> float:
        """When the plan is at rest for good (end of the stop shift) [s]."""
        return self.plan.duration - self.footsteps.final_standing_time

    def final_feet(self) -> dict:
        return {Side.LEFT: self.footsteps.final_left, Side.RIGHT: self.footsteps.final_right}


@dataclass(frozen=True)
class ReplanReport:
    """What one replan did."""

    time: float  # [s]
    accepted: bool
    continuity_jump: float  # [m, m/s], largest of position and velocity
    zmp_offset: np.ndarray  # (2,) [m], world
    steps: tuple = field(default=())  # the new steps ahead
    reason: str = ""


def _piece(footsteps: FootstepPlan, plan: ZmpComPlan, step_height: float,
           next_step: int, terrain: KnownTerrain | None = None) -> WalkPiece:
    soles = {} if terrain is None else dict(sole_length=terrain.sole_length,
                                            sole_width=terrain.sole_width)
    swings = tuple(SwingFootTrajectory(footsteps, side, step_height, **soles)
                   for side in (Side.LEFT, Side.RIGHT))
    return WalkPiece(footsteps, plan, swings, next_step)


def _flat_footsteps(footsteps) -> tuple:
    """The footsteps, after checking that none has a surface of its own (module
    docstring)."""
    steps = tuple(footsteps)
    for j, step in enumerate(steps):
        if isinstance(step, Footstep) and step.surface != FLAT:
            raise InputError(
                f"footsteps[{j}] surface (z, roll, pitch) = {step.surface!r}: an online "
                f"walk's footsteps are (side, x, y, yaw); the known terrain gives each "
                f"sole its height and tilt")
    return steps


def _placed(footsteps: FootstepPlan, terrain: KnownTerrain | None) -> FootstepPlan:
    return footsteps if terrain is None else terrain.place(footsteps)


def _timing(gait: GaitParameters, final_standing_time: float) -> dict:
    T = gait.step_period
    return dict(step_period=T, double_support_change_time=gait.double_support_change_time,
                stop_shift_time=T / 2, final_standing_time=final_standing_time)


def standing_piece(left, right, gait: GaitParameters,
                   step_height: float = DEFAULT_STEP_HEIGHT,
                   final_standing_time: float = 1.0,
                   terrain: KnownTerrain | None = None) -> WalkPiece:
    """Standing at rest over the feet `left`, `right` (x, y, yaw) from t = 0."""
    footsteps = _placed(FootstepPlan(tuple(left), tuple(right), (),
                                     initial_standing_time=0.0,
                                     start_shift_time=gait.step_period / 2,
                                     **_timing(gait, final_standing_time)), terrain)
    return _piece(footsteps, plan_zmp_and_com(footsteps, gait), step_height, 0, terrain)


def is_standing(piece: WalkPiece, t: float) -> bool:
    """Whether the piece is at rest for good at t (no step ahead)."""
    if not piece.footsteps.steps:
        return True  # a plan without steps is at rest throughout
    return piece.next_replan_time is None and t >= piece.rest_time


def start_walk(piece: WalkPiece, t: float, reference, command, gait: GaitParameters,
               limits: StepLimits, preview_steps: int = 2,
               footsteps: tuple = (), terrain: KnownTerrain | None = None) -> WalkPiece:
    """A walk from rest at time t [s]: from the command (reference: R at t) or, if given,
    the footstep list (its first step swings first). On known terrain, InputError if
    the terrain refuses the footsteps."""
    if not is_standing(piece, t):
        raise InputError(f"start_walk at t = {t!r} s: the robot is not standing")
    feet = piece.final_feet()
    T = gait.step_period
    if footsteps:
        steps = _flat_footsteps(footsteps)
    else:
        steps = tuple(steps_ahead(feet, first_swing_for(command), reference, command,
                                  t + T / 2, t, T, limits, preview_steps))
    old = piece.footsteps
    new = _placed(FootstepPlan(
        feet[Side.LEFT], feet[Side.RIGHT], steps, initial_standing_time=t,
        start_shift_time=T / 2, initial_left_surface=old.final_left_surface,
        initial_right_surface=old.final_right_surface,
        **_timing(gait, old.final_standing_time)), terrain)
    return _piece(new, plan_zmp_and_com(new, gait), piece.swings[0].step_height, 0,
                  terrain)


def replan_walk(piece: WalkPiece, reference, command, gait: GaitParameters,
                limits: StepLimits, preview_steps: int = 2,
                footsteps: tuple = (), terrain: KnownTerrain | None = None
                ) -> tuple[WalkPiece, ReplanReport]:
    """At the piece's next liftoff: the new steps ahead and their exact replan.

    reference: R at that liftoff; footsteps, if given, replace the command's steps (the
    first must be the foot that lifts off). Returns the piece to go on with (the new
    one, or the old one if the replan is refused) and a report.
    """
    t_r = piece.next_replan_time
    if t_r is None:
        raise InputError("replan_walk: the piece has no liftoff ahead")
    old = piece.footsteps
    swing = old.steps[piece.next_step].side
    feet = {side: np.array(pose) for side, pose in old.foot_poses(t_r).items()}
    T = gait.step_period
    if footsteps:
        if Side(footsteps[0].side) != swing:
            raise InputError(f"footsteps[0].side = {Side(footsteps[0].side).name}: the "
                             f"{swing.name} foot lifts off next")
        steps = _flat_footsteps(footsteps)
    else:
        steps = tuple(steps_ahead(feet, swing, reference, command, t_r, t_r, T, limits,
                                  preview_steps))
    surfaces = old.foot_surfaces(t_r)
    state = piece.plan.sample(t_r)
    advanced = WalkPiece(piece.footsteps, piece.plan, piece.swings, piece.next_step + 1)
    try:
        # The first liftoff at exactly t_r: initial stand + start shift = t_r / 2 + t_r / 2.
        new = _placed(FootstepPlan(
            tuple(feet[Side.LEFT]), tuple(feet[Side.RIGHT]), steps,
            initial_standing_time=t_r / 2, start_shift_time=t_r / 2,
            initial_left_surface=surfaces[Side.LEFT],
            initial_right_surface=surfaces[Side.RIGHT],
            **_timing(gait, old.final_standing_time)), terrain)
        replan = replan_zmp_and_com(new, gait, t_r, state.com, state.com_velocity)
    except InputError as e:
        return advanced, ReplanReport(t_r, False, math.nan, np.full(2, np.nan), steps,
                                      str(e))
    jump = continuity_jump(piece.plan, replan.plan, t_r)
    support = feet[swing.other()]
    half_length = limits.sole_length / 2 - ZMP_SOLE_MARGIN
    half_width = limits.sole_width / 2 - ZMP_SOLE_MARGIN
    if not zmp_in_sole(replan.zmp_offset, support[2], half_length, half_width):
        return advanced, ReplanReport(t_r, False, jump, replan.zmp_offset, steps,
                                      "the ZMP would leave the support sole")
    if not jump <= MAX_CONTINUITY_JUMP:
        return advanced, ReplanReport(t_r, False, jump, replan.zmp_offset, steps,
                                      "the CoM would jump")
    return (_piece(new, replan.plan, piece.swings[0].step_height, 1, terrain),
            ReplanReport(t_r, True, jump, replan.zmp_offset, steps))


def reference_after_steps(steps, half_width: float) -> np.ndarray:
    """The path pose a footstep list leaves the robot at: its last landing offset back
    by the half width (the pose between it and a foot closing beside it)."""
    last = steps[-1]
    return foot_on_path((last.x, last.y, last.yaw), Side(last.side).other(), half_width)


@dataclass(frozen=True)
class OnlineWalkState:
    """Everything an online walk keeps between control ticks."""

    piece: WalkPiece
    reference: np.ndarray  # (3,) R: x, y [m], heading [rad], the integrated command
    queue: tuple = ()  # scripted footsteps ahead (Footstep), used before the command
    replans: int = 0  # accepted
    rejected: int = 0
    max_jump: float = 0.0  # the largest CoM jump of an accepted replan [m, m/s]
    max_zmp_offset: float = 0.0  # the largest |d| of an accepted replan [m]
    committed: tuple = ()  # the landing decided last: (side, x, y, yaw, touchdown time)
    last_report: ReplanReport | None = None
    clipping: tuple = ()  # the last command clipped to the limits (raw), () if none
    clipped_ticks: int = 0  # control ticks with a clipped command
    terrain: KnownTerrain | None = None  # the known terrain the footsteps are put on
    start_retry_time: float = -math.inf  # [s] no start from rest before (refused)
    # The terrain refused a landing: the reference waits between the feet the walk
    # stops on, until a plan is accepted (a reference that ran on would ask for a
    # landing as far ahead as the time stood).
    held: bool = False

    def __deepcopy__(self, memo) -> "OnlineWalkState":
        # Immutable (frozen, and nothing in it is ever written after construction):
        # a copy may share it. Drake copies abstract state at every unrestricted update,
        # and a deep copy of the plans cost ~0.4 ms per control tick.
        return self

    def __copy__(self) -> "OnlineWalkState":
        return self

    def with_queue(self, queue) -> "OnlineWalkState":
        return dataclasses.replace(self, queue=tuple(queue))

    def with_clipping(self, clipping: tuple, clipped_ticks: int) -> "OnlineWalkState":
        return dataclasses.replace(self, clipping=clipping, clipped_ticks=clipped_ticks)


def initial_walk_state(left, right, gait: GaitParameters,
                       step_height: float = DEFAULT_STEP_HEIGHT,
                       final_standing_time: float = 1.0,
                       terrain: KnownTerrain | None = None) -> OnlineWalkState:
    """Standing over `left`, `right`; the reference is the pose between the feet. On
    known terrain (`terrain`) every footstep is put on its surface (module docstring)."""
    piece = standing_piece(left, right, gait, step_height, final_standing_time, terrain)
    return OnlineWalkState(piece, _between(left, right), terrain=terrain)


def _between(left, right) -> np.ndarray:
    """The path pose (x, y, heading) between two feet (x, y, yaw)."""
    mid = 0.5 * (np.array(left[:2]) + np.array(right[:2]))
    return np.array([mid[0], mid[1], 0.5 * (left[2] + right[2])])


def advance_walk(state: OnlineWalkState, t: float, dt: float, command,
                 gait: GaitParameters, limits: StepLimits,
                 preview_steps: int = 2) -> OnlineWalkState:
    """One control tick at time t [s] of period dt: the replan due at a liftoff within
    half a tick, or a start from standing, then the reference moved on by the
    (clipped) command over dt."""
    from drake_walk.gait.online_footsteps import integrate_pose

    piece, reference, queue = state.piece, state.reference, state.queue
    changes = {}
    due = piece.next_replan_time
    moving = bool(np.any(np.asarray(command) != 0.0))
    if due is not None and due <= t + 0.5 * dt:
        new_piece, report = replan_walk(piece, reference, command, gait, limits,
                                        preview_steps, footsteps=queue,
                                        terrain=state.terrain)
        if report.accepted:
            step = new_piece.footsteps.steps[0]
            changes.update(replans=state.replans + 1,
                           max_jump=max(state.max_jump, report.continuity_jump),
                           max_zmp_offset=max(state.max_zmp_offset,
                                              float(np.hypot(*report.zmp_offset))))
        else:
            step = piece.footsteps.steps[piece.next_step]
            changes.update(rejected=state.rejected + 1)
        changes.update(held=state.terrain is not None and not report.accepted)
        if queue:
            queue = queue[1:]
            if not queue:  # the list is done: the command goes on from where it left
                reference = reference_after_steps(new_piece.footsteps.steps,
                                                  limits.half_stance_width)
        piece = new_piece
        changes.update(last_report=report, committed=(
            float(step.side), step.x, step.y, step.yaw, step.touchdown_time))
    elif (moving or queue) and is_standing(piece, t) and t >= state.start_retry_time:
        try:
            started = start_walk(piece, t, reference, command, gait, limits,
                                 preview_steps, footsteps=queue, terrain=state.terrain)
        except InputError as e:
            if state.terrain is None:
                raise
            # The terrain refuses these footsteps: stand, and try again a little later.
            changes.update(rejected=state.rejected + 1, start_retry_time=t + (
                START_RETRY_PERIODS * gait.step_period), held=True,
                last_report=ReplanReport(t, False, math.nan, np.full(2, np.nan), (),
                                         str(e)))
        else:
            # Both at rest over the same feet: the CoM does not move (kept in the record).
            changes.update(max_jump=max(state.max_jump,
                                        continuity_jump(piece.plan, started.plan, t)),
                           held=False)
            piece = started
    if changes.get("held", state.held):
        feet = piece.final_feet()
        reference = _between(feet[Side.LEFT], feet[Side.RIGHT])
    else:
        reference = integrate_pose(reference, command, dt)
    return dataclasses.replace(state, piece=piece, reference=reference, queue=queue,
                               **changes)


def footsteps_from_rows(rows) -> tuple:
    """(side, x, y, yaw) rows as Footsteps (side 0/'left' or 1/'right')."""
    out = []
    for j, row in enumerate(rows):
        if isinstance(row, Footstep):
            out.append(row)
            continue
        side, x, y, yaw = row
        if isinstance(side, str):
            side = {"left": Side.LEFT, "right": Side.RIGHT}.get(side)
        try:
            side = Side(int(side))
        except (TypeError, ValueError):
            raise InputError(f"footsteps[{j}].side = {row[0]!r}: must be left or right")
        pose = tuple(float(v) for v in (x, y, yaw))
        if not all(math.isfinite(v) for v in pose):
            raise InputError(f"footsteps[{j}] = {row!r}: x, y, yaw must be finite")
        out.append(Footstep(side, *pose))
    for j in range(1, len(out)):
        if out[j].side == out[j - 1].side:
            raise InputError(f"footsteps[{j}].side = {out[j].side.name}: sides must "
                             f"alternate")
    return tuple(out)
