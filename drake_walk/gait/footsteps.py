"""Footstep plans: where the feet land and when (the timeline of paper Sec. III, Fig. 2).

A plan is the two initial foot poses, the ordered landings of the swing foot, and the
gait timing. Poses are (x, y, yaw) of the sole frame (its origin is the sole center, on
the ground) in world [m, rad]. Each sole also rests on a surface: its center's height z
[m] and the surface's tilt as the sole frame's roll and pitch [rad], R_WS = Rz(yaw)
Ry(pitch) Rx(roll) (Drake's RollPitchYaw). They default to 0, flat ground at z = 0,
which is every plan the generators make; `place_on_terrain` lifts a plan onto a height
map (and, given its normal, tilts the soles).

Timeline (times from 0):

1. initial stand, ``initial_standing_time`` (default 0.5 s): double support, at rest over
   the midpoint of the initial feet;
2. start shift, ``start_shift_time`` (default T/2): double support, the ZMP ramps from
   that midpoint towards the first swing foot so that the CoM starts moving;
3. for each step j: single support on the other foot for T - 2 t_d (the swing foot lifts
   at its start, ``liftoff_time``, and lands at its end, ``touchdown_time``), then - except
   after the last step - double support for 2 t_d (the paper's two t_d halves that
   straddle the boundary between periods);
4. stop shift, ``stop_shift_time`` (default T/2): double support, the ZMP ramps to the
   midpoint of the final feet;
5. final stand, ``final_standing_time`` (default 0.5 s), at rest over that midpoint.

Step j's single support therefore starts at
``initial_standing_time + start_shift_time + j T``: consecutive steps are one paper
period T apart, as in Eq. (4)-(13).

The generators default to the LEFT foot swinging first, so the RIGHT foot supports the
first single support; with that choice :func:`straight_walk` reproduces the paper's
periodic pattern (period k supported by the left foot at +A for even k) from the second
single support on.
"""

import dataclasses
import enum
import math
from dataclasses import dataclass, field

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GaitParameters

MAX_FOOT_YAW_CHANGE = math.pi / 2
"""The largest yaw change [rad] of one foot in one step that a plan accepts."""

MAX_SURFACE_TILT = math.pi / 4
"""The largest roll or pitch [rad] of a sole's surface that a plan accepts (a foot does
not stand on steeper ground)."""

MAX_GLIDE_LIFT = 0.1
"""The most [m] a planner may add to the step height over one glide."""

FLAT = (0.0, 0.0, 0.0)
"""The surface (z [m], roll [rad], pitch [rad]) of a sole on flat ground at z = 0."""


class Side(enum.IntEnum):
    """A foot. The values are the `side` column of footstep arrays."""

    LEFT = 0
    RIGHT = 1

    def other(self) -> "Side":
        return Side(1 - int(self))


class SupportPhase(enum.IntEnum):
    """Which feet carry the robot: the values of `support_phase` arrays."""

    DOUBLE = 0
    LEFT = 1
    RIGHT = 2


class PhaseKind(enum.Enum):
    """The kind of one timeline interval (see the module docstring)."""

    INITIAL_STAND = "initial_stand"
    START_SHIFT = "start_shift"
    SINGLE_SUPPORT = "single_support"
    DOUBLE_SUPPORT = "double_support"
    STOP_SHIFT = "stop_shift"
    FINAL_STAND = "final_stand"


@dataclass(frozen=True)
class Footstep:
    """One landing of a swing foot: its sole pose in world and its swing timing.

    liftoff_time and touchdown_time [s] are filled in by the FootstepPlan that holds the
    step (NaN until then). z, roll, pitch: the surface the sole lands on (the sole
    center's height and the sole frame's tilt, see the module docstring); 0 on flat
    ground.
    """

    side: Side
    x: float  # [m]
    y: float  # [m]
    yaw: float  # [rad]
    liftoff_time: float = math.nan  # [s]
    touchdown_time: float = math.nan  # [s]
    z: float = 0.0  # [m], height of the sole center
    roll: float = 0.0  # [rad]
    pitch: float = 0.0  # [rad]
    # The swing to this landing glides (drake_walk.gait.swing): set by a planner that
    # checked it against the terrain, where no edge between the footprints needs the
    # lift-move-set-down swing.
    glide: bool = False
    # [m] added to the walk's step height over this landing's glide, set by a planner
    # where the glide clears a crest by the edge margin only lifted higher.
    glide_lift: float = 0.0
    # (tau_a, tau_b): the phases between which a lift-move-set-down swing to this
    # landing moves horizontally, set by a planner that checked them against the
    # terrain; () for the swing's own conservative window (drake_walk.gait.swing).
    swing_window: tuple = ()

    @property
    def pose(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.yaw)

    @property
    def surface(self) -> tuple[float, float, float]:
        """(z [m], roll [rad], pitch [rad]) of the surface under the sole."""
        return (self.z, self.roll, self.pitch)

    @property
    def position(self) -> tuple[float, float, float]:
        """(x, y, z) [m] of the sole center in world."""
        return (self.x, self.y, self.z)


@dataclass(frozen=True)
class Phase:
    """One interval [t_start, t_end) of the timeline."""

    kind: PhaseKind
    t_start: float  # [s]
    t_end: float  # [s]
    support: SupportPhase
    step_index: int  # the step whose single support this is or that it follows; -1 before


def _finite_pose(name: str, pose) -> tuple[float, float, float]:
    try:
        values = tuple(float(v) for v in pose)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {pose!r}: must be a pose (x, y, yaw) of 3 numbers")
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError(f"{name} = {pose!r}: must be a pose (x, y, yaw) of 3 finite numbers")
    return values


def _finite_surface(name: str, surface) -> tuple[float, float, float]:
    try:
        values = tuple(float(v) for v in surface)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {surface!r}: must be a surface (z, roll, pitch) of 3 "
                         f"numbers")
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise InputError(f"{name} = {surface!r}: must be a surface (z, roll, pitch) of 3 "
                         f"finite numbers")
    if max(abs(values[1]), abs(values[2])) > MAX_SURFACE_TILT:
        raise InputError(f"{name} = {surface!r}: roll and pitch must be within "
                         f"+-{MAX_SURFACE_TILT:.4g} rad")
    return values


def surface_tilt(normal, yaw: float) -> tuple[float, float]:
    """(roll, pitch) [rad] that put the z axis of a sole frame of heading `yaw` [rad]
    along the surface normal `normal` (3,) in world (R_WS = Rz(yaw) Ry(pitch) Rx(roll))."""
    n = np.asarray(normal, dtype=float)
    norm = float(np.linalg.norm(n))
    if n.shape != (3,) or not (math.isfinite(norm) and norm > 0) or n[2] <= 0:
        raise InputError(f"normal = {normal!r}: must be a finite 3-vector pointing up")
    n = n / norm
    c, s = math.cos(yaw), math.sin(yaw)
    # The normal in the yawed frame: Ry(pitch) Rx(roll) e_z = (cos r sin p, -sin r,
    # cos r cos p).
    nx, ny, nz = c * n[0] + s * n[1], -s * n[0] + c * n[1], n[2]
    return math.atan2(-ny, math.hypot(nx, nz)), math.atan2(nx, nz)


def _positive(name: str, value, allow_zero: bool = False) -> float:
    ok = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool)
    if ok:
        value = float(value)
        ok = math.isfinite(value) and (value >= 0 if allow_zero else value > 0)
    if not ok:
        bound = ">= 0" if allow_zero else "> 0"
        raise InputError(f"{name} = {value!r}: must be a finite number {bound} s")
    return value


@dataclass(frozen=True)
class FootstepPlan:
    """Initial feet, ordered swing-foot landings and timing (see the module docstring).

    ``start_shift_time`` and ``stop_shift_time`` default (None) to step_period / 2. Each
    step's liftoff_time and touchdown_time are (re)computed at construction. The plan is
    validated at construction: sides alternate, all values finite, durations positive,
    a foot's yaw changes by at most MAX_FOOT_YAW_CHANGE per step, surfaces tilt by at
    most MAX_SURFACE_TILT. initial_left_surface and initial_right_surface are the
    initial soles' (z [m], roll [rad], pitch [rad]), flat at z = 0 by default.
    """

    initial_left: tuple[float, float, float]  # (x [m], y [m], yaw [rad])
    initial_right: tuple[float, float, float]
    steps: tuple[Footstep, ...] = ()
    step_period: float = 1.0  # T [s]
    double_support_change_time: float = 0.1  # t_d [s]
    initial_standing_time: float = 0.5  # [s]
    start_shift_time: float | None = None  # [s]; None -> step_period / 2
    stop_shift_time: float | None = None  # [s]; None -> step_period / 2
    final_standing_time: float = 0.5  # [s]
    initial_left_surface: tuple[float, float, float] = FLAT  # (z [m], roll, pitch [rad])
    initial_right_surface: tuple[float, float, float] = FLAT
    phases: tuple[Phase, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        put("initial_left", _finite_pose("plan.initial_left", self.initial_left))
        put("initial_right", _finite_pose("plan.initial_right", self.initial_right))
        for name in ("initial_left_surface", "initial_right_surface"):
            put(name, _finite_surface(f"plan.{name}", getattr(self, name)))
        T = _positive("plan.step_period", self.step_period)
        t_d = self.double_support_change_time
        t_d_ok = isinstance(t_d, (int, float, np.floating)) and math.isfinite(t_d)
        if not (t_d_ok and 0 < t_d < T / 2):
            raise InputError(
                f"plan.double_support_change_time = {t_d!r}: must be in (0, step_period/2)"
                f" = (0, {T / 2:g}) s")
        put("step_period", T)
        put("double_support_change_time", float(t_d))
        for name in ("start_shift_time", "stop_shift_time"):
            if getattr(self, name) is None:
                put(name, T / 2)
            put(name, _positive(f"plan.{name}", getattr(self, name)))
        for name in ("initial_standing_time", "final_standing_time"):
            put(name, _positive(f"plan.{name}", getattr(self, name), allow_zero=True))
        put("steps", self._validated_steps(tuple(self.steps)))
        put("phases", self._build_phases())

    def _validated_steps(self, steps: tuple) -> tuple[Footstep, ...]:
        T, t_d = self.step_period, self.double_support_change_time
        t0 = self.initial_standing_time + self.start_shift_time
        last_yaw = {Side.LEFT: self.initial_left[2], Side.RIGHT: self.initial_right[2]}
        out = []
        previous_side = None
        for j, step in enumerate(steps):
            if not isinstance(step, Footstep):
                raise InputError(f"plan.steps[{j}] = {step!r}: must be a Footstep")
            try:
                side = Side(int(step.side))
            except (TypeError, ValueError):
                raise InputError(
                    f"plan.steps[{j}].side = {step.side!r}: must be Side.LEFT (0) or "
                    f"Side.RIGHT (1)")
            pose = _finite_pose(f"plan.steps[{j}] pose", step.pose)
            if previous_side is not None and side == previous_side:
                raise InputError(
                    f"plan.steps[{j}].side = {side.name}: sides must alternate (steps[{j - 1}]"
                    f" is also {side.name}); expected {side.other().name}")
            dyaw = pose[2] - last_yaw[side]
            if abs(dyaw) > MAX_FOOT_YAW_CHANGE:
                raise InputError(
                    f"plan.steps[{j}].yaw = {pose[2]!r}: the {side.name} foot turns by "
                    f"{dyaw:.4g} rad; must be within +-{MAX_FOOT_YAW_CHANGE:.4g} rad of its "
                    f"previous yaw {last_yaw[side]:.4g}")
            last_yaw[side] = pose[2]
            previous_side = side
            z, roll, pitch = _finite_surface(f"plan.steps[{j}] surface", step.surface)
            liftoff = t0 + j * T
            out.append(Footstep(side, *pose, liftoff_time=liftoff,
                                touchdown_time=liftoff + T - 2 * t_d, z=z, roll=roll,
                                pitch=pitch, glide=bool(step.glide),
                                glide_lift=_glide_lift(j, step.glide_lift),
                                swing_window=_window(j, step.swing_window)))
        return tuple(out)

    def _build_phases(self) -> tuple[Phase, ...]:
        phases = []
        t = 0.0

        def add(kind, duration, support, index):
            nonlocal t
            if duration > 0:
                phases.append(Phase(kind, t, t + duration, support, index))
            t += duration

        add(PhaseKind.INITIAL_STAND, self.initial_standing_time, SupportPhase.DOUBLE, -1)
        add(PhaseKind.START_SHIFT, self.start_shift_time, SupportPhase.DOUBLE, -1)
        n = len(self.steps)
        T, t_d = self.step_period, self.double_support_change_time
        t_first = t
        for j, step in enumerate(self.steps):
            t = t_first + j * T  # no accumulated round-off: matches liftoff_time exactly
            support = SupportPhase.RIGHT if step.side == Side.LEFT else SupportPhase.LEFT
            add(PhaseKind.SINGLE_SUPPORT, T - 2 * t_d, support, j)
            if j < n - 1:
                add(PhaseKind.DOUBLE_SUPPORT, 2 * t_d, SupportPhase.DOUBLE, j)
        add(PhaseKind.STOP_SHIFT, self.stop_shift_time, SupportPhase.DOUBLE, n - 1)
        add(PhaseKind.FINAL_STAND, self.final_standing_time, SupportPhase.DOUBLE, n - 1)
        return tuple(phases)

    # ----- queries ---------------------------------------------------------------------

    @property
    def duration(self) -> float:
        """End time of the final stand [s]."""
        return self.phases[-1].t_end

    @property
    def final_left(self) -> tuple[float, float, float]:
        return self._last_pose(Side.LEFT, len(self.steps))

    @property
    def final_right(self) -> tuple[float, float, float]:
        return self._last_pose(Side.RIGHT, len(self.steps))

    @property
    def final_left_surface(self) -> tuple[float, float, float]:
        return self._last_surface(Side.LEFT, len(self.steps))

    @property
    def final_right_surface(self) -> tuple[float, float, float]:
        return self._last_surface(Side.RIGHT, len(self.steps))

    @property
    def is_flat(self) -> bool:
        """Whether every sole of the plan rests on flat ground at z = 0."""
        return (self.initial_left_surface == FLAT and self.initial_right_surface == FLAT
                and all(s.surface == FLAT for s in self.steps))

    def initial_midpoint(self) -> np.ndarray:
        """(x, y) midpoint of the initial feet [m]."""
        return 0.5 * (np.array(self.initial_left[:2]) + np.array(self.initial_right[:2]))

    def final_midpoint(self) -> np.ndarray:
        """(x, y) midpoint of the final feet [m]."""
        return 0.5 * (np.array(self.final_left[:2]) + np.array(self.final_right[:2]))

    def initial_midpoint_height(self) -> float:
        """Mean height of the initial soles' centers [m]."""
        return 0.5 * (self.initial_left_surface[0] + self.initial_right_surface[0])

    def final_midpoint_height(self) -> float:
        """Mean height of the final soles' centers [m]."""
        return 0.5 * (self.final_left_surface[0] + self.final_right_surface[0])

    def _last_surface(self, side: Side, n_steps_landed: int) -> tuple[float, float, float]:
        """The surface (z, roll, pitch) under the side's footprint after n landings."""
        for step in reversed(self.steps[:n_steps_landed]):
            if step.side == side:
                return step.surface
        return self.initial_left_surface if side == Side.LEFT else self.initial_right_surface

    def _last_pose(self, side: Side, n_steps_landed: int) -> tuple[float, float, float]:
        """The side's footprint after the first n_steps_landed landings."""
        for step in reversed(self.steps[:n_steps_landed]):
            if step.side == side:
                return step.pose
        return self.initial_left if side == Side.LEFT else self.initial_right

    def phase_index(self, t) -> np.ndarray:
        """Index into `phases` of the interval holding each t (clamped to the timeline)."""
        starts = np.array([p.t_start for p in self.phases])
        i = np.searchsorted(starts, np.asarray(t, dtype=float), side="right") - 1
        return np.clip(i, 0, len(self.phases) - 1)

    def phase_at(self, t: float) -> Phase:
        """The timeline interval holding time t [s]."""
        return self.phases[int(self.phase_index(float(t)))]

    def support_phase(self, t) -> np.ndarray:
        """SupportPhase values (0 double, 1 left, 2 right) at times t, same shape as t."""
        supports = np.array([int(p.support) for p in self.phases])
        return supports[self.phase_index(t)]

    def steps_landed(self, t: float) -> int:
        """How many steps have touched down at time t [s]."""
        return sum(1 for s in self.steps if s.touchdown_time <= t)

    def foot_poses(self, t: float) -> dict[Side, tuple[float, float, float]]:
        """Each foot's current footprint at t; a swinging foot's is the one it left."""
        n = self.steps_landed(t)
        return {side: self._last_pose(side, n) for side in Side}

    def foot_surfaces(self, t: float) -> dict[Side, tuple[float, float, float]]:
        """Each foot's current surface (z, roll, pitch) at t; a swinging foot's is the
        one it left."""
        n = self.steps_landed(t)
        return {side: self._last_surface(side, n) for side in Side}

    def stance_poses(self, t: float) -> dict[Side, tuple[float, float, float]]:
        """The poses of the feet on the ground at t [s] (one in single support, else two)."""
        poses = self.foot_poses(t)
        support = self.phase_at(t).support
        if support == SupportPhase.LEFT:
            return {Side.LEFT: poses[Side.LEFT]}
        if support == SupportPhase.RIGHT:
            return {Side.RIGHT: poses[Side.RIGHT]}
        return poses

    def swing_interval(self, j: int) -> tuple[float, float]:
        """(liftoff_time, touchdown_time) of step j [s]."""
        return self.steps[j].liftoff_time, self.steps[j].touchdown_time


def footstep_array(plan: FootstepPlan, surfaces: bool = False) -> np.ndarray:
    """All footprints in order, (2 + steps, 4) rows (side, x, y, yaw): the initial left
    and right feet, then each landing. With `surfaces`, (2 + steps, 7) rows (side, x, y,
    yaw, z, roll, pitch)."""
    rows = [(Side.LEFT, *plan.initial_left), (Side.RIGHT, *plan.initial_right)]
    rows += [(s.side, s.x, s.y, s.yaw) for s in plan.steps]
    if not surfaces:
        return np.array(rows, dtype=float).reshape(-1, 4)
    extra = [plan.initial_left_surface, plan.initial_right_surface]
    extra += [s.surface for s in plan.steps]
    return np.column_stack([np.array(rows, dtype=float).reshape(-1, 4),
                            np.array(extra, dtype=float).reshape(-1, 3)])


def place_on_terrain(plan: FootstepPlan, height, normal=None) -> FootstepPlan:
    """The same plan with every sole (the initial ones and each landing) on a terrain.

    height(x, y) -> z [m] is the terrain under the sole center; normal(x, y) -> (3,)
    its upward normal, from which each sole's roll and pitch follow (`surface_tilt`,
    with the sole's yaw); without `normal` the soles stay level (stairs, steps). Poses
    and timing are unchanged.
    """
    if not isinstance(plan, FootstepPlan):
        raise InputError(f"plan = {plan!r}: must be a FootstepPlan")

    def surface(name, x, y, yaw):
        try:
            z = float(height(x, y))
        except (TypeError, ValueError):
            raise InputError(f"height({x!r}, {y!r}) at {name}: must return a number [m]")
        roll, pitch = (0.0, 0.0) if normal is None else surface_tilt(normal(x, y), yaw)
        return _finite_surface(f"{name} surface on the terrain", (z, roll, pitch))

    steps = tuple(dataclasses.replace(step, **dict(zip(
        ("z", "roll", "pitch"), surface(f"steps[{j}]", step.x, step.y, step.yaw))))
        for j, step in enumerate(plan.steps))
    return dataclasses.replace(
        plan, steps=steps,
        initial_left_surface=surface("initial_left", *plan.initial_left),
        initial_right_surface=surface("initial_right", *plan.initial_right))


def _window(j: int, window) -> tuple:
    """A step's swing_window, checked: () or (tau_a, tau_b), 0 <= tau_a < tau_b <= 1."""
    window = tuple(window)
    if window == ():
        return ()
    if len(window) != 2 or not all(isinstance(v, (int, float, np.floating))
                                   and math.isfinite(v) for v in window) \
            or not 0.0 <= window[0] < window[1] <= 1.0:
        raise InputError(f"plan.steps[{j}].swing_window = {window!r}: must be () or "
                         f"(tau_a, tau_b) with 0 <= tau_a < tau_b <= 1")
    return (float(window[0]), float(window[1]))


def _glide_lift(j: int, lift) -> float:
    """A step's glide_lift [m], checked: finite, in [0, MAX_GLIDE_LIFT]."""
    if not (isinstance(lift, (int, float, np.floating)) and math.isfinite(lift)
            and 0.0 <= lift <= MAX_GLIDE_LIFT):
        raise InputError(f"plan.steps[{j}].glide_lift = {lift!r}: must be in "
                         f"[0, {MAX_GLIDE_LIFT}] m")
    return float(lift)


# ----- generators ------------------------------------------------------------------------


def _step_count(steps) -> int:
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 0:
        raise InputError(f"steps = {steps!r}: must be an integer >= 0")
    return int(steps)


def _side(name: str, value) -> Side:
    try:
        return Side(int(value))
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: must be Side.LEFT (0) or Side.RIGHT (1)")


def _timing(gait: GaitParameters, timing: dict) -> dict:
    gait.validate()
    allowed = {"initial_standing_time", "start_shift_time", "stop_shift_time",
               "final_standing_time"}
    for key in timing:
        if key not in allowed:
            raise InputError(f"timing argument {key!r}: must be one of {sorted(allowed)}")
    return dict(step_period=gait.step_period,
                double_support_change_time=gait.double_support_change_time, **timing)


def _plan_on_path(gait, first_swing, path, timing) -> FootstepPlan:
    """Footprints offset by +-A to the left/right of path poses (x, y, heading).

    path[0] is the initial pose (both feet), path[j + 1] the pose of landing j.
    """
    A = gait.half_step_width

    def foot(pose, side):
        x, y, th = pose
        s = A if side == Side.LEFT else -A
        return (x - s * math.sin(th), y + s * math.cos(th), th)

    steps = []
    side = first_swing
    for pose in path[1:]:
        steps.append(Footstep(side, *foot(pose, side)))
        side = side.other()
    return FootstepPlan(foot(path[0], Side.LEFT), foot(path[0], Side.RIGHT), tuple(steps),
                        **_timing(gait, timing))


def turning_walk(gait: GaitParameters, steps: int, yaw_per_step: float,
                 first_swing: Side = Side.LEFT, **timing) -> FootstepPlan:
    """Walk along an arc: each landing turns the path heading by yaw_per_step [rad].

    The path starts at the origin heading +x with the feet at y = +-A. Landing j (j <
    steps - 1) is at path pose j + 1, which advances B (first step) or 2B (later steps)
    along the mean heading of its ends, with heading (j + 1) yaw_per_step; the last step
    brings the swing foot beside the other one (same path pose). yaw_per_step = 0 is
    straight_walk; B = 0 turns in place. |yaw_per_step| <= pi/4 (each foot then turns by
    at most pi/2 per step). timing: initial_standing_time, start_shift_time,
    stop_shift_time, final_standing_time [s] (see FootstepPlan).
    """
    n = _step_count(steps)
    first_swing = _side("first_swing", first_swing)
    if not (isinstance(yaw_per_step, (int, float, np.floating)) and math.isfinite(yaw_per_step)
            and abs(yaw_per_step) <= MAX_FOOT_YAW_CHANGE / 2):
        raise InputError(f"yaw_per_step = {yaw_per_step!r}: must be a finite angle in "
                         f"[-{MAX_FOOT_YAW_CHANGE / 2:.4g}, {MAX_FOOT_YAW_CHANGE / 2:.4g}] rad")
    gait.validate()
    B = gait.half_step_length
    path = [(0.0, 0.0, 0.0)]
    for j in range(n):
        x, y, th = path[-1]
        if j == n - 1:
            path.append(path[-1])  # the last step closes: feet side by side
            continue
        length = B if j == 0 else 2 * B
        th_new = (j + 1) * yaw_per_step
        mean = 0.5 * (th + th_new)
        path.append((x + length * math.cos(mean), y + length * math.sin(mean), th_new))
    return _plan_on_path(gait, first_swing, path, timing)


def straight_walk(gait: GaitParameters, steps: int, first_swing: Side = Side.LEFT,
                  **timing) -> FootstepPlan:
    """Walk straight along +x, the paper's pattern in the middle.

    The feet start at x = 0, y = +-A. The first step is a half step (landing at x = B),
    the following steps are full steps (landing j at x = (2j + 1)B, so single support
    j + 1 is the paper's period j: support foot at (2j + 1)B, step length 2B, alternating
    y = +-A), and the last step brings the swing foot beside the other foot. A 1-step
    plan steps in place; a 0-step plan only stands (and shifts, without moving).
    """
    return turning_walk(gait, steps, 0.0, first_swing=first_swing, **timing)


def sideways_walk(gait: GaitParameters, steps: int, step_width: float,
                  first_swing: Side | None = None, **timing) -> FootstepPlan:
    """Walk sideways by step_width [m] (> 0 to the left) per stride, feet along y.

    Steps come in pairs: the leading foot steps out by step_width, the trailing foot
    follows by step_width, back to the nominal width 2A. With an odd count the last step
    is the leading foot stepping in place, so the plan ends with the feet side by side.
    first_swing defaults to the leading foot (LEFT for step_width >= 0). |step_width|
    <= 0.5 m.
    """
    n = _step_count(steps)
    if not (isinstance(step_width, (int, float, np.floating)) and math.isfinite(step_width)
            and abs(step_width) <= 0.5):
        raise InputError(f"step_width = {step_width!r}: must be a finite length in "
                         f"[-0.5, 0.5] m")
    lead = Side.LEFT if step_width >= 0 else Side.RIGHT
    first_swing = lead if first_swing is None else _side("first_swing", first_swing)
    gait.validate()
    A = gait.half_step_width
    offset = {Side.LEFT: A, Side.RIGHT: -A}
    shift = 0.0
    side = first_swing
    rows = []
    for j in range(n):
        if side == first_swing and j < n - 1:
            shift += step_width  # a leading step opens the stance
        rows.append((side, 0.0, offset[side] + shift, 0.0))
        side = side.other()
    return footstep_plan_from_list(gait, rows, initial_left=(0.0, A, 0.0),
                                   initial_right=(0.0, -A, 0.0), allow_empty=True, **timing)


def _pose_and_surface(name: str, value) -> tuple[tuple, tuple]:
    """An initial foot given as (x, y, yaw), (x, y, yaw, z) or (x, y, yaw, z, roll,
    pitch): its pose and surface."""
    try:
        values = tuple(value)
    except TypeError:
        values = (value,)
    if len(values) in (4, 6):
        surface = values[3:] + (0.0,) * (6 - len(values))
        return (_finite_pose(name, values[:3]), _finite_surface(name, surface))
    return _finite_pose(name, values), FLAT


def footstep_plan_from_list(gait: GaitParameters, rows, initial_left=None,
                            initial_right=None, allow_empty: bool = False,
                            **timing) -> FootstepPlan:
    """A plan from explicit landings: rows (side, x, y, yaw), side 0/Side.LEFT or 1/RIGHT.

    A row may also carry the surface it lands on: (side, x, y, yaw, z) or (side, x, y,
    yaw, z, roll, pitch) [m, rad]; 4-value rows land on flat ground at z = 0.
    initial_left and initial_right default to (0, +-A, 0); they too may be (x, y, yaw,
    z) or (x, y, yaw, z, roll, pitch). The timing comes from gait (T, t_d) and the
    keyword arguments initial_standing_time, start_shift_time, stop_shift_time,
    final_standing_time [s]. An empty list is an error unless allow_empty (use
    straight_walk(gait, 0) to stand).
    """
    if not isinstance(gait, GaitParameters):
        raise InputError(f"gait = {gait!r}: must be a GaitParameters")
    gait.validate()
    A = gait.half_step_width
    initial_left = (0.0, A, 0.0) if initial_left is None else initial_left
    initial_right = (0.0, -A, 0.0) if initial_right is None else initial_right
    try:
        rows = [tuple(r) for r in rows]
    except TypeError:
        raise InputError(f"footstep rows {rows!r}: must be a list of (side, x, y, yaw) rows")
    for j, row in enumerate(rows):
        if len(row) not in (4, 5, 7):
            raise InputError(f"footstep rows[{j}] = {row!r}: must be (side, x, y, yaw), "
                             f"4 values (or 5 with z, 7 with z, roll, pitch)")
    if not rows and not allow_empty:
        raise InputError("footstep rows: the list is empty; must hold at least one "
                         "(side, x, y, yaw) row")
    steps = []
    for j, row in enumerate(rows):
        side, x, y, yaw = row[:4]
        side = _side(f"footstep rows[{j}].side", side)
        try:
            pose = tuple(float(v) for v in (x, y, yaw))
        except (TypeError, ValueError):
            pose = (math.nan,)
        if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
            raise InputError(f"footstep rows[{j}] = {rows[j]!r}: x, y, yaw must be finite "
                             f"numbers")
        surface = _finite_surface(f"footstep rows[{j}] surface",
                                  row[4:] + (0.0,) * (7 - len(row)))
        steps.append(Footstep(side, *pose, z=surface[0], roll=surface[1],
                              pitch=surface[2]))
    left, left_surface = _pose_and_surface("initial_left", initial_left)
    right, right_surface = _pose_and_surface("initial_right", initial_right)
    return FootstepPlan(left, right, tuple(steps), **_timing(gait, timing),
                        initial_left_surface=left_surface,
                        initial_right_surface=right_surface)
