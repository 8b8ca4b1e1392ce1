"""Swing-foot trajectories of a footstep plan: sole pose and velocity in world.

During one of its swings (liftoff -> touchdown, tau = (t - liftoff) / (touchdown -
liftoff) in [0, 1]) a foot's horizontal position and yaw blend from the footprint it
left to its landing with the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero
velocity and acceleration at both ends), and its height is
step_height * 64 tau^3 (1 - tau)^3 (peak step_height at tau = 1/2, zero velocity and
acceleration at liftoff and touchdown). Otherwise the foot rests on its current
footprint (z = 0: the sole frame origin is on the ground). Yaw is not wrapped: a plan
bounds each foot's yaw change per step (footsteps.MAX_FOOT_YAW_CHANGE).

Between heights (a step up or down, a ramp: the footprints differ in height or are
tilted) the swing lifts, moves and sets down so that the sole clears the terrain it
passes over by `edge_clearance` (EDGE_CLEARANCE, 3 cm, by default) vertically:

- z_high is the highest point of the two footprints (their sole rectangles resting on
  their surfaces; the centers if no sole size is given) and `drop` the most a sole
  corner can hang below the sole center at either end's tilt;
- the sole center rises from z0 with the quintic over the first RISE_FRACTION of the
  swing to the apex z_top = z_high + drop + step_height, stays there, and sets down to
  z1 over the last RISE_FRACTION (zero velocity and acceleration at both ends and at
  the joins);
- the horizontal position and the orientation (yaw, roll, pitch) blend with the
  quintic only while the sole's lowest point is at least z_high + edge_clearance, i.e.
  from the moment the rise passes z_top - (step_height - edge_clearance) until the
  descent comes back to it. Before, the foot lifts straight up off its footprint;
  after, it comes straight down onto the next one.

Two tilted footprints on one plane with one orientation (steps along a ramp) have no
edge between them: that swing glides, the flat swing's blend carrying the sole along
the plane from one footprint to the other (height z0 + s(tau) (z1 - z0)) with
step_height * 64 tau^3 (1 - tau)^3 on top, so its horizontal motion takes the whole
swing, as on flat ground.

So, over terrain no higher than the two footprints between them (a step, a stair, a
ramp), every part of the sole that has left its footprint is at least edge_clearance
above it: an edge is cleared by that margin. `swing_clearance` measures it against a
terrain height map, for any terrain. A swing between level footprints at one height
is the flat one above, lifted to that height: flat plans give exactly the trajectories
they always had.
"""

import bisect
import functools
import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import FootstepPlan, Side

DEFAULT_STEP_HEIGHT = 0.05
"""Peak swing height [m] of the sole above the ground."""

EDGE_CLEARANCE = 0.03
"""The vertical margin [m] by which a swing between heights clears the terrain it
passes over (step edges)."""

GLIDE_TOLERANCE = 1e-3
"""How far [m] the terrain may reach into a glide's path without its lift before the
glide must clear it by the edge margin: the sole turning from one footprint's tilt to
the other's dips its rim by a fraction of a millimetre as it lands."""

RISE_FRACTION = 0.4
"""The fraction of a swing between heights over which the sole rises to its apex (and,
at the end, sets down): the apex plateau in between is where most of the horizontal
motion happens."""


@dataclass
class FootSample:
    """A foot's sole frame in world at N times (SI units). Its rotation is
    R_WS = Rz(yaw) Ry(pitch) Rx(roll); roll and pitch are 0 on flat ground."""

    t: np.ndarray  # (N,) [s]
    position: np.ndarray  # (N, 3) [m]
    yaw: np.ndarray  # (N,) [rad]
    velocity: np.ndarray  # (N, 3) [m/s]
    yaw_rate: np.ndarray  # (N,) [rad/s]
    roll: np.ndarray | None = None  # (N,) [rad]
    pitch: np.ndarray | None = None  # (N,) [rad]
    roll_rate: np.ndarray | None = None  # (N,) [rad/s]
    pitch_rate: np.ndarray | None = None  # (N,) [rad/s]

    def __post_init__(self):
        for name in ("roll", "pitch", "roll_rate", "pitch_rate"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros(len(self.t)))


def quintic_blend(tau):
    """s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and ds/dtau, for tau in [0, 1]."""
    tau = np.asarray(tau, dtype=float)
    s = tau ** 3 * (10 - 15 * tau + 6 * tau * tau)
    ds = 30 * tau * tau * (1 - tau) ** 2
    return s, ds


def _blend(tau: float) -> tuple[float, float]:
    """quintic_blend for one tau, in Python floats, to the bit (numpy squares by a
    product, Python's ** 2 by pow)."""
    u = 1 - tau
    return tau ** 3 * (10 - 15 * tau + 6 * tau * tau), 30 * tau * tau * (u * u)


def height_profile(tau):
    """64 tau^3 (1 - tau)^3 (peak 1 at tau = 1/2) and its derivative in tau."""
    tau = np.asarray(tau, dtype=float)
    u = 1 - tau
    return 64 * tau ** 3 * u ** 3, 192 * tau * tau * u * u * (u - tau)


def _inverse_quintic(value: float) -> float:
    """The u in [0, 1] with s(u) = value (s increases on [0, 1]), by bisection."""
    low, high = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (low + high)
        if mid ** 3 * (10 - 15 * mid + 6 * mid * mid) < value:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (Drake's RollPitchYaw convention)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def angular_velocity_of_rpy_rates(pitch, yaw, roll_rate, pitch_rate, yaw_rate):
    """(omega_x, omega_y, omega_z) [rad/s] in world of R = Rz(yaw) Ry(pitch) Rx(roll)
    moving at the angle rates: yaw_rate e_z + pitch_rate Rz e_y + roll_rate Rz Ry e_x
    (floats or arrays of the same shape)."""
    cy, sy = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(pitch), np.sin(pitch)
    return (-sy * pitch_rate + cy * cp * roll_rate,
            cy * pitch_rate + sy * cp * roll_rate,
            yaw_rate - sp * roll_rate)


def rotations_rpy(roll, pitch, yaw) -> np.ndarray:
    """rotation_rpy for arrays (N,): (N, 3, 3)."""
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    return np.stack([
        np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], -1),
        np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], -1),
        np.stack([-sp, cp * sr, cp * cr], -1)], -2)


def sole_corners(pose, surface, sole_length: float, sole_width: float) -> np.ndarray:
    """(4, 3) world corners [m] of a sole rectangle resting on its surface: pose (x, y,
    yaw), surface (z, roll, pitch), centered on the sole frame."""
    x, y, yaw = pose
    z, roll, pitch = surface
    R = rotation_rpy(roll, pitch, yaw)
    half = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * [sole_length / 2,
                                                               sole_width / 2]
    local = np.column_stack([half, np.zeros(4)])
    return np.array([x, y, z]) + local @ R.T


def _angular_velocity(roll, pitch, yaw, roll_rate, pitch_rate, yaw_rate):
    """World angular velocity (N, 3) of R = Rz(yaw) Ry(pitch) Rx(roll) from the angle
    rates: yaw_rate e_z + pitch_rate Rz e_y + roll_rate Rz Ry e_x."""
    cy, sy = np.cos(yaw), np.sin(yaw)
    cp, sp = np.cos(pitch), np.sin(pitch)
    return np.column_stack([-sy * pitch_rate + cy * cp * roll_rate,
                            cy * pitch_rate + sy * cp * roll_rate,
                            yaw_rate - sp * roll_rate])


def _on_one_plane(pose0, surface0, pose1, surface1, tolerance: float = 1e-9) -> bool:
    """Whether two tilted footprints rest on one plane with one orientation (two soles
    on the same slope, heading the same way): the sole can move between them parallel
    to the plane."""
    (z0, r0, p0), (z1, r1, p1) = surface0, surface1
    if r0 != r1 or p0 != p1 or (r0 == 0.0 and p0 == 0.0):
        return False
    n0 = rotation_rpy(r0, p0, pose0[2])[:, 2]
    n1 = rotation_rpy(r1, p1, pose1[2])[:, 2]
    offset = np.array([pose1[0] - pose0[0], pose1[1] - pose0[1], z1 - z0])
    return bool(np.abs(n0 - n1).max() <= tolerance and abs(n0 @ offset) <= tolerance)


def _checked_side(plan, side) -> Side:
    """`side` as a Side, after checking that `plan` is a FootstepPlan."""
    if not isinstance(plan, FootstepPlan):
        raise InputError(f"plan = {plan!r}: must be a FootstepPlan")
    try:
        return Side(int(side))
    except (TypeError, ValueError):
        raise InputError(f"side = {side!r}: must be Side.LEFT (0) or Side.RIGHT (1)")


class SwingFootTrajectory:
    """The sole pose and velocity of one foot (side) of a plan, at any time t [s].

    step_height [m]: the apex above the higher footprint (module docstring);
    edge_clearance [m]: the margin of a swing between heights, < step_height;
    sole_length, sole_width [m]: the sole rectangle, used for the corners of tilted
    footprints (0: the sole center only, enough for level soles).
    """

    def __init__(self, plan: FootstepPlan, side: Side,
                 step_height: float = DEFAULT_STEP_HEIGHT,
                 edge_clearance: float = EDGE_CLEARANCE, sole_length: float = 0.0,
                 sole_width: float = 0.0):
        side = _checked_side(plan, side)
        if not (isinstance(step_height, (int, float, np.floating))
                and np.isfinite(step_height) and 0 <= step_height <= 0.5):
            raise InputError(f"step_height = {step_height!r}: must be in [0, 0.5] m")
        for name, value in (("edge_clearance", edge_clearance),
                            ("sole_length", sole_length), ("sole_width", sole_width)):
            if not (isinstance(value, (int, float, np.floating)) and np.isfinite(value)
                    and 0 <= value <= 1.0):
                raise InputError(f"{name} = {value!r}: must be in [0, 1] m")
        self.plan = plan
        self.side = side
        self.step_height = float(step_height)
        self.edge_clearance = float(edge_clearance)
        self.sole_length, self.sole_width = float(sole_length), float(sole_width)
        start = plan.initial_left if side == Side.LEFT else plan.initial_right
        mine = [s for s in plan.steps if s.side == side]
        self._liftoff = np.array([s.liftoff_time for s in mine])
        self._touchdown = np.array([s.touchdown_time for s in mine])
        poses = np.array([start] + [s.pose for s in mine], dtype=float).reshape(-1, 3)
        self._liftoff_list = self._liftoff.tolist()
        self._touchdown_list = self._touchdown.tolist()
        self._from = poses[:-1]
        self._to = poses[1:]
        self._initial = poses[0]
        # The same poses as Python floats for state_at, the per-tick path: indexing a
        # numpy row and its scalars costs more than the arithmetic (same numbers).
        self._from_rows = self._from.tolist()
        self._to_rows = self._to.tolist()
        self._initial_row = self._initial.tolist()
        start_surface = (plan.initial_left_surface if side == Side.LEFT
                         else plan.initial_right_surface)
        surfaces = np.array([start_surface] + [s.surface for s in mine],
                            dtype=float).reshape(-1, 3)
        self._glides = [s.glide for s in mine]
        self._glide_lifts = [s.glide_lift for s in mine]
        self._windows = [s.swing_window for s in mine]
        # Flat: every footprint level at z = 0, the code paths of flat ground only.
        self.flat = bool((surfaces == 0.0).all())
        if not self.flat:
            self._surfaces = surfaces
            self._shape = self._swing_shapes(poses, surfaces)
            # state_at's rows in Python floats: (x, y, yaw, z, roll, pitch) of each
            # footprint, and each swing's shape.
            self._footprint_rows = np.column_stack([poses, surfaces]).tolist()
            self._shape_rows = self._shape.tolist()

    def _swing_shapes(self, poses, surfaces) -> np.ndarray:
        """Per swing (rows): shaped (1), level at one height (0) or a glide (2), z_top,
        tau_a, tau_b (module docstring), and the height [m] of the lift on top of a
        level swing or a glide."""
        H, m = self.step_height, self.edge_clearance
        L, W = self.sole_length, self.sole_width
        rows = []
        for j in range(len(poses) - 1):
            (z0, r0, p0), (z1, r1, p1) = surfaces[j], surfaces[j + 1]
            if z0 == z1 and r0 == r1 == p0 == p1 == 0.0:
                rows.append((0.0, z0 + H, 0.0, 1.0, H))
                continue
            if self._glides[j] or _on_one_plane(poses[j], surfaces[j], poses[j + 1],
                                                surfaces[j + 1]):
                # Along one slope there is no edge between the footprints to lift over:
                # the swing glides along the plane with the flat swing's lift on top,
                # its horizontal motion spread over the whole swing. The shaped swing
                # would squeeze it into the apex plateau (about half the swing), four
                # times the swing leg's acceleration and its push on the ZMP.
                lift = H + self._glide_lifts[j]
                rows.append((2.0, max(z0, z1) + lift, 0.0, 1.0, lift))
                continue
            if not H > m:
                raise InputError(
                    f"step_height = {H!r}: a swing between heights (step {j} of the "
                    f"{self.side.name} foot) needs step_height > edge_clearance = {m!r} m")
            z_high = max(sole_corners(poses[j], surfaces[j], L, W)[:, 2].max(),
                         sole_corners(poses[j + 1], surfaces[j + 1], L, W)[:, 2].max())
            drop = (L / 2 * math.sin(max(abs(p0), abs(p1)))
                    + W / 2 * math.sin(max(abs(r0), abs(r1))))
            z_top = z_high + drop + H
            clear = z_top - (H - m)  # the center's height with the sole clear
            r = RISE_FRACTION
            tau_a = r * _inverse_quintic((clear - z0) / (z_top - z0))
            tau_b = 1.0 - r + r * _inverse_quintic((z_top - clear) / (z_top - z1))
            if self._windows[j]:
                tau_a, tau_b = self._windows[j]
            rows.append((1.0, z_top, tau_a, tau_b, H))
        return np.array(rows, dtype=float).reshape(-1, 5)

    def horizontal_window(self, swing: int) -> tuple[float, float]:
        """(tau_a, tau_b) of this foot's swing number `swing` (0: its first): the
        phases between which the sole moves horizontally; (0, 1) for the flat swing
        and a glide."""
        if self.flat or self._shape[swing, 0] != 1.0:
            return (0.0, 1.0)
        return (float(self._shape[swing, 2]), float(self._shape[swing, 3]))

    def evaluate(self, t) -> FootSample:
        """Pose and velocity at times t (vectorised)."""
        if not self.flat:
            return self._evaluate_with_heights(t)
        t = np.atleast_1d(np.asarray(t, dtype=float))
        N = len(t)
        pose = np.tile(self._initial, (N, 1))
        vel = np.zeros((N, 3))  # (xdot, ydot, yaw rate)
        z = np.zeros(N)
        zdot = np.zeros(N)
        if len(self._liftoff):
            started, jj, duration, tau, swinging = self._swing_phase(t)
            s, ds = quintic_blend(tau)
            hz, dhz = height_profile(tau)
            delta = self._to[jj] - self._from[jj]
            moving = self._from[jj] + s[:, None] * delta
            pose = np.where(swinging[:, None], moving, pose)
            pose = np.where((started & ~swinging)[:, None], self._to[jj], pose)
            rate = (ds / duration)[:, None] * delta
            vel = np.where(swinging[:, None], rate, vel)
            z = np.where(swinging, self.step_height * hz, 0.0)
            zdot = np.where(swinging, self.step_height * dhz / duration, 0.0)
        return FootSample(
            t=t,
            position=np.column_stack([pose[:, 0], pose[:, 1], z]),
            yaw=pose[:, 2].copy(),
            velocity=np.column_stack([vel[:, 0], vel[:, 1], zdot]),
            yaw_rate=vel[:, 2].copy(),
        )

    def _swing_phase(self, t: np.ndarray):
        """For each time: whether the first swing has begun, the index of the swing
        under way or last done, its duration [s], its phase tau in [0, 1], and whether
        the foot is in the air."""
        j = np.searchsorted(self._liftoff, t, side="right") - 1
        started = j >= 0
        jj = np.where(started, j, 0)
        duration = self._touchdown[jj] - self._liftoff[jj]
        tau = np.clip((t - self._liftoff[jj]) / duration, 0.0, 1.0)
        swinging = started & (t < self._touchdown[jj])
        return started, jj, duration, tau, swinging

    def _evaluate_with_heights(self, t) -> FootSample:
        """evaluate() for footprints at heights or tilted (module docstring)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        N = len(t)
        # (x, y, yaw, z, roll, pitch) of the footprints; rates in the same order.
        footprints = np.column_stack([np.vstack([self._initial, self._to]),
                                      self._surfaces])
        state = np.tile(footprints[0], (N, 1))
        rate = np.zeros((N, 6))
        if len(self._liftoff):
            started, jj, duration, tau, swinging = self._swing_phase(t)
            start, end = footprints[jj], footprints[jj + 1]
            shaped, z_top, tau_a, tau_b, lift = self._shape[jj].T
            shaped = shaped == 1.0  # 0: level at one height, 2: a glide
            # Level at one height: the flat swing, lifted to it.
            s_flat, ds_flat = quintic_blend(tau)
            hz, dhz = height_profile(tau)
            # Between heights: rise, plateau, set down; horizontal in [tau_a, tau_b].
            r = RISE_FRACTION
            q_up, dq_up = quintic_blend(np.clip(tau / r, 0.0, 1.0))
            q_down, dq_down = quintic_blend(np.clip((tau - (1 - r)) / r, 0.0, 1.0))
            z0, z1 = start[:, 3], end[:, 3]
            z_shaped = z0 + (z_top - z0) * q_up + (z1 - z_top) * q_down
            dz_shaped = ((z_top - z0) * dq_up + (z1 - z_top) * dq_down) / r
            window = tau_b - tau_a
            s_win, ds_win = quintic_blend(np.clip((tau - tau_a) / window, 0.0, 1.0))
            s = np.where(shaped, s_win, s_flat)
            ds = np.where(shaped, ds_win / window, ds_flat)
            # Level or along one plane: z follows the flat blend from z0 to z1 (z1 = z0
            # when level, the flat swing lifted) with the step height on top.
            z = np.where(shaped, z_shaped, z0 + s_flat * (z1 - z0) + lift * hz)
            dz = np.where(shaped, dz_shaped, ds_flat * (z1 - z0) + lift * dhz)
            delta = end - start
            moving = start + s[:, None] * delta
            moving[:, 3] = z
            moving_rate = (ds / duration)[:, None] * delta
            moving_rate[:, 3] = dz / duration
            state = np.where(swinging[:, None], moving, state)
            state = np.where((started & ~swinging)[:, None], end, state)
            rate = np.where(swinging[:, None], moving_rate, rate)
        return FootSample(
            t=t, position=state[:, [0, 1, 3]].copy(), yaw=state[:, 2].copy(),
            velocity=rate[:, [0, 1, 3]].copy(), yaw_rate=rate[:, 2].copy(),
            roll=state[:, 4].copy(), pitch=state[:, 5].copy(),
            roll_rate=rate[:, 4].copy(), pitch_rate=rate[:, 5].copy())

    def state_at(self, t: float) -> "FootState":
        """The pose and velocity at one time t [s] (scalar math: the per-tick path)."""
        if not self.flat:
            return self._state_with_heights(float(t))
        t = float(t)
        j = bisect.bisect_right(self._liftoff_list, t) - 1
        if j < 0:
            x, y, yaw = self._initial_row
            return FootState(np.array([x, y, 0.0]), yaw, np.zeros(3), 0.0)
        if t >= self._touchdown_list[j]:
            x, y, yaw = self._to_rows[j]
            return FootState(np.array([x, y, 0.0]), yaw, np.zeros(3), 0.0)
        duration = self._touchdown_list[j] - self._liftoff_list[j]
        tau = min(max((t - self._liftoff_list[j]) / duration, 0.0), 1.0)
        s = tau ** 3 * (10 - 15 * tau + 6 * tau * tau)
        ds = 30 * tau * tau * (1 - tau) ** 2
        u = 1 - tau
        height = 64 * tau ** 3 * u ** 3
        height_rate = 192 * tau * tau * u * u * (u - tau)
        (x0, y0, yaw0), (x1, y1, yaw1) = self._from_rows[j], self._to_rows[j]
        dx, dy, dyaw = x1 - x0, y1 - y0, yaw1 - yaw0
        rate = ds / duration
        return FootState(
            np.array([x0 + s * dx, y0 + s * dy, self.step_height * height]),
            yaw0 + s * dyaw,
            np.array([rate * dx, rate * dy, self.step_height * height_rate / duration]),
            rate * dyaw)

    def _state_with_heights(self, t: float) -> "FootState":
        """state_at on footprints at heights or tilted: _evaluate_with_heights' formulas
        in Python floats (numpy's overhead on one time was ~200 us a call)."""
        j = bisect.bisect_right(self._liftoff_list, t) - 1
        rows = self._footprint_rows
        if j < 0 or t >= self._touchdown_list[j]:
            x, y, yaw, z, roll, pitch = rows[0 if j < 0 else j + 1]
            return FootState(np.array([x, y, z]), yaw, np.zeros(3), 0.0, roll, pitch)
        duration = self._touchdown_list[j] - self._liftoff_list[j]
        tau = min(max((t - self._liftoff_list[j]) / duration, 0.0), 1.0)
        shaped, z_top, tau_a, tau_b, lift = self._shape_rows[j]
        start, end = rows[j], rows[j + 1]
        z0, z1 = start[3], end[3]
        if shaped == 1.0:  # between heights: rise, plateau, set down
            r = RISE_FRACTION
            q_up, dq_up = _blend(min(max(tau / r, 0.0), 1.0))
            q_down, dq_down = _blend(min(max((tau - (1 - r)) / r, 0.0), 1.0))
            z = z0 + (z_top - z0) * q_up + (z1 - z_top) * q_down
            dz = ((z_top - z0) * dq_up + (z1 - z_top) * dq_down) / r
            window = tau_b - tau_a
            s, ds = _blend(min(max((tau - tau_a) / window, 0.0), 1.0))
            ds = ds / window
        else:  # level, or along one plane: the flat blend with the lift on top
            s, ds = _blend(tau)
            u = 1 - tau
            hz = 64 * tau ** 3 * u ** 3
            dhz = 192 * tau * tau * u * u * (u - tau)
            z = z0 + s * (z1 - z0) + lift * hz
            dz = ds * (z1 - z0) + lift * dhz
        rate = ds / duration
        x, y, yaw, _, roll, pitch = (a + s * (b - a) for a, b in zip(start, end))
        dx, dy, dyaw, _, droll, dpitch = (rate * (b - a) for a, b in zip(start, end))
        return FootState(np.array([x, y, z]), yaw, np.array([dx, dy, dz / duration]),
                         dyaw, roll, pitch, droll, dpitch)

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(R, p) at time t: the sole's rotation matrix (yaw about world z; roll and
        pitch too on tilted footprints) and position."""
        sample = self.evaluate(float(t))
        if not self.flat:
            return (rotation_rpy(sample.roll[0], sample.pitch[0], sample.yaw[0]),
                    sample.position[0])
        c, s = np.cos(sample.yaw[0]), np.sin(sample.yaw[0])
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return R, sample.position[0]

    def pose_matrix(self, t: float) -> np.ndarray:
        """The 4x4 homogeneous transform X_WS of the sole frame S at time t."""
        R, p = self.pose(t)
        X = np.eye(4)
        X[:3, :3] = R
        X[:3, 3] = p
        return X

    def spatial_velocity(self, t: float) -> np.ndarray:
        """[omega; v] (6,) of the sole frame in world at t, Drake's SpatialVelocity order:
        angular velocity (0, 0, yaw rate) [rad/s] first, then the translational velocity of
        the sole frame origin [m/s]."""
        sample = self.evaluate(float(t))
        if not self.flat:
            omega = _angular_velocity(sample.roll, sample.pitch, sample.yaw,
                                      sample.roll_rate, sample.pitch_rate, sample.yaw_rate)
            return np.concatenate([omega[0], sample.velocity[0]])
        return np.concatenate([[0.0, 0.0, sample.yaw_rate[0]], sample.velocity[0]])


def swing_trajectories(plan: FootstepPlan, step_height: float = DEFAULT_STEP_HEIGHT
                       ) -> dict[Side, SwingFootTrajectory]:
    """Both feet's trajectories, keyed by Side."""
    return {side: SwingFootTrajectory(plan, side, step_height) for side in Side}


@dataclass
class FootState:
    """One foot's sole frame in world at one time (SI units); R_WS = Rz(yaw)
    Ry(pitch) Rx(roll), roll and pitch 0 on flat ground."""

    position: np.ndarray  # (3,) [m]
    yaw: float  # [rad]
    velocity: np.ndarray  # (3,) [m/s]
    yaw_rate: float  # [rad/s]
    roll: float = 0.0  # [rad]
    pitch: float = 0.0  # [rad]
    roll_rate: float = 0.0  # [rad/s]
    pitch_rate: float = 0.0  # [rad/s]


@functools.lru_cache(maxsize=16)
def _cached_trajectory(plan: FootstepPlan, side: Side, step_height: float):
    return SwingFootTrajectory(plan, side, step_height)


def foot_state(plan: FootstepPlan, side: Side, t: float,
               step_height: float = DEFAULT_STEP_HEIGHT) -> FootState:
    """The pose and velocity of `side`'s sole at time t [s] (trajectories are cached)."""
    side = _checked_side(plan, side)
    return _cached_trajectory(plan, side, float(step_height)).state_at(t)


# ----- clearance against a terrain --------------------------------------------------------


@dataclass(frozen=True)
class SwingClearance:
    """How a foot's swings clear a terrain (see `swing_clearance`).

    edge_clearance: the smallest height [m] of the sole above terrain that rises above
    its footprints' surfaces (step edges, obstacles) anywhere outside its footprints
    (inf if the swings pass over none); penetration: the smallest height [m] of the
    sole above the terrain anywhere (< 0: the sole goes into it); time [s], point (3,)
    [m] and step (the plan's step index) of the smallest edge clearance.
    """

    edge_clearance: float
    penetration: float
    time: float
    point: np.ndarray
    step: int

    def clears(self, margin: float = EDGE_CLEARANCE, tolerance: float = 1e-6) -> bool:
        """Whether every edge is cleared by `margin` [m] and nothing is penetrated."""
        return (self.edge_clearance >= margin - tolerance
                and self.penetration >= -tolerance)


def _inside(points_xy: np.ndarray, corners_xy: np.ndarray, tolerance: float) -> np.ndarray:
    """Whether each point (M, 2) is inside the convex quadrilateral corners_xy (4, 2)
    (counter-clockwise or clockwise), within tolerance [m]."""
    edges = np.roll(corners_xy, -1, axis=0) - corners_xy
    rel = points_xy[:, None, :] - corners_xy[None, :, :]
    cross = edges[None, :, 0] * rel[:, :, 1] - edges[None, :, 1] * rel[:, :, 0]
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    signed = cross / np.where(lengths > 0, lengths, 1.0)[None, :]
    return (signed >= -tolerance).all(axis=1) | (signed <= tolerance).all(axis=1)


def _plane_height(points_xy, pose, surface) -> np.ndarray:
    """Height [m] at points_xy (M, 2) of the plane of a footprint's surface."""
    x, y, yaw = pose
    z, roll, pitch = surface
    n = rotation_rpy(roll, pitch, yaw)[:, 2]
    return z - (n[0] * (points_xy[:, 0] - x) + n[1] * (points_xy[:, 1] - y)) / n[2]


def _terrain(height, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """height(x, y) on arrays, or point by point if the callable takes scalars only."""
    try:
        z = np.asarray(height(x, y), dtype=float)
        if z.shape == x.shape:
            return z
    except (TypeError, ValueError):
        pass
    return np.array([float(height(a, b)) for a, b in zip(x.tolist(), y.tolist())])


def swing_clearance(trajectory, height, sole_length: float, sole_width: float,
                    samples_per_swing: int = 200, grid: tuple[int, int] = (9, 5),
                    tolerance: float = 1e-6, steps=None) -> SwingClearance:
    """The clearance of a foot's swings over a terrain height map (pure geometry).

    trajectory: a SwingFootTrajectory (or several, an iterable: the worst is returned);
    height(x, y) -> z [m]: the terrain, called with arrays (or scalars); the sole is a
    sole_length x sole_width [m] rectangle centered on its frame, sampled on a grid of
    points (edges and corners included) at samples_per_swing times inside each swing.

    A sole point's clearance is its height above the terrain under it. Where the
    terrain is no higher than the lower of the two footprints' surface planes, or the
    point is over one of the two footprints, it only has to be >= 0 (the sole leaves
    and lands there: `penetration`). Elsewhere the terrain rises above the ground the
    foot walks on (an edge, a riser, an obstacle) and the clearance there is
    `edge_clearance`, which `SwingClearance.clears(margin)` compares with the margin.
    A glide has no lift-move-set-down to keep it above its footprints' planes; for it
    the edges are where the terrain rises more than GLIDE_TOLERANCE into the path the
    sole would take without its lift (step_height 64 tau^3 (1 - tau)^3): over a
    ramp's foot the terrain stays below that path, over a crest it may rise into it. `steps`: the plan's step
    indices to check (default all).
    """
    if isinstance(trajectory, SwingFootTrajectory):
        trajectories = [trajectory]
    else:
        trajectories = list(trajectory)
    n_l, n_w = grid
    u, v = np.meshgrid(np.linspace(-0.5, 0.5, n_l) * sole_length,
                       np.linspace(-0.5, 0.5, n_w) * sole_width, indexing="ij")
    local = np.column_stack([u.ravel(), v.ravel(), np.zeros(u.size)])  # (G, 3)
    worst = SwingClearance(math.inf, math.inf, math.nan, np.full(3, np.nan), -1)
    for foot in trajectories:
        plan = foot.plan
        mine = [(j, s) for j, s in enumerate(plan.steps) if s.side == foot.side]
        start = plan.initial_left if foot.side == Side.LEFT else plan.initial_right
        start_surface = (plan.initial_left_surface if foot.side == Side.LEFT
                         else plan.initial_right_surface)
        footprints = [(start, start_surface)] + [(s.pose, s.surface) for _, s in mine]
        for k, (j, step) in enumerate(mine):
            if steps is not None and j not in steps:
                continue
            fraction = (np.arange(samples_per_swing) + 0.5) / samples_per_swing
            t = step.liftoff_time + fraction * (step.touchdown_time - step.liftoff_time)
            sample = foot.evaluate(t)
            R = rotations_rpy(sample.roll, sample.pitch, sample.yaw)  # (N, 3, 3)
            points = (sample.position[:, None, :]
                      + np.einsum("nij,gj->ngi", R, local)).reshape(-1, 3)  # (N G, 3)
            xy = points[:, :2]
            ground = _terrain(height, xy[:, 0].copy(), xy[:, 1].copy())
            clearance = points[:, 2] - ground
            ends = footprints[k], footprints[k + 1]
            over_footprint = np.zeros(len(points), dtype=bool)
            low = np.full(len(points), np.inf)
            for pose, surface in ends:
                corners = sole_corners(pose, surface, sole_length, sole_width)[:, :2]
                over_footprint |= _inside(xy, corners, tolerance)
                low = np.minimum(low, _plane_height(xy, pose, surface))
            if not foot.flat and foot._shape[k, 0] == 2.0:
                lift = np.repeat(foot._shape[k, 4] * height_profile(fraction)[0],
                                 len(local))
                edge = ~over_footprint & (ground > points[:, 2] - lift + GLIDE_TOLERANCE)
            else:
                edge = ~over_footprint & (ground > low + tolerance)
            penetration = float(clearance.min())
            if edge.any():
                i = int(np.flatnonzero(edge)[np.argmin(clearance[edge])])
                edge_clearance, when = float(clearance[i]), float(t[i // len(local)])
                point = points[i].copy()
            else:
                edge_clearance, when, point = math.inf, math.nan, np.full(3, np.nan)
            if edge_clearance < worst.edge_clearance or (
                    edge_clearance == worst.edge_clearance
                    and penetration < worst.penetration):
                worst = SwingClearance(edge_clearance, min(penetration, worst.penetration),
                                       when, point, j)
            elif penetration < worst.penetration:
                worst = SwingClearance(worst.edge_clearance, penetration, worst.time,
                                       worst.point, worst.step)
    return worst
