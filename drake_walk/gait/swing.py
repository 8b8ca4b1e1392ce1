"""Swing-foot trajectories of a footstep plan: sole pose and velocity in world.

During one of its swings (liftoff -> touchdown, tau = (t - liftoff) / (touchdown -
liftoff) in [0, 1]) a foot's horizontal position and yaw blend from the footprint it
left to its landing with the quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero
velocity and acceleration at both ends), and its height is
step_height * 64 tau^3 (1 - tau)^3 (peak step_height at tau = 1/2, zero velocity and
acceleration at liftoff and touchdown). Otherwise the foot rests on its current
footprint (z = 0: the sole frame origin is on the ground). Yaw is not wrapped: a plan
bounds each foot's yaw change per step (footsteps.MAX_FOOT_YAW_CHANGE).
"""

import bisect
import functools
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import FootstepPlan, Side

DEFAULT_STEP_HEIGHT = 0.05
"""Peak swing height [m] of the sole above the ground."""


@dataclass
class FootSample:
    """A foot's sole frame in world at N times (SI units)."""

    t: np.ndarray  # (N,) [s]
    position: np.ndarray  # (N, 3) [m]
    yaw: np.ndarray  # (N,) [rad]
    velocity: np.ndarray  # (N, 3) [m/s]
    yaw_rate: np.ndarray  # (N,) [rad/s]


def quintic_blend(tau):
    """s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and ds/dtau, for tau in [0, 1]."""
    tau = np.asarray(tau, dtype=float)
    s = tau ** 3 * (10 - 15 * tau + 6 * tau * tau)
    ds = 30 * tau * tau * (1 - tau) ** 2
    return s, ds


def height_profile(tau):
    """64 tau^3 (1 - tau)^3 (peak 1 at tau = 1/2) and its derivative in tau."""
    tau = np.asarray(tau, dtype=float)
    u = 1 - tau
    return 64 * tau ** 3 * u ** 3, 192 * tau * tau * u * u * (u - tau)


def _checked_side(plan, side) -> Side:
    """`side` as a Side, after checking that `plan` is a FootstepPlan."""
    if not isinstance(plan, FootstepPlan):
        raise InputError(f"plan = {plan!r}: must be a FootstepPlan")
    try:
        return Side(int(side))
    except (TypeError, ValueError):
        raise InputError(f"side = {side!r}: must be Side.LEFT (0) or Side.RIGHT (1)")


class SwingFootTrajectory:
    """The sole pose and velocity of one foot (side) of a plan, at any time t [s]."""

    def __init__(self, plan: FootstepPlan, side: Side,
                 step_height: float = DEFAULT_STEP_HEIGHT):
        side = _checked_side(plan, side)
        if not (isinstance(step_height, (int, float, np.floating))
                and np.isfinite(step_height) and 0 <= step_height <= 0.5):
            raise InputError(f"step_height = {step_height!r}: must be in [0, 0.5] m")
        self.plan = plan
        self.side = side
        self.step_height = float(step_height)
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

    def evaluate(self, t) -> FootSample:
        """Pose and velocity at times t (vectorised)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        N = len(t)
        pose = np.tile(self._initial, (N, 1))
        vel = np.zeros((N, 3))  # (xdot, ydot, yaw rate)
        z = np.zeros(N)
        zdot = np.zeros(N)
        if len(self._liftoff):
            j = np.searchsorted(self._liftoff, t, side="right") - 1
            started = j >= 0
            jj = np.where(started, j, 0)
            duration = self._touchdown[jj] - self._liftoff[jj]
            tau = np.clip((t - self._liftoff[jj]) / duration, 0.0, 1.0)
            swinging = started & (t < self._touchdown[jj])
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

    def state_at(self, t: float) -> "FootState":
        """The pose and velocity at one time t [s] (scalar math: the per-tick path)."""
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

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(R, p) at time t: the sole's rotation matrix (yaw about world z) and position."""
        sample = self.evaluate(float(t))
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
        return np.concatenate([[0.0, 0.0, sample.yaw_rate[0]], sample.velocity[0]])


def swing_trajectories(plan: FootstepPlan, step_height: float = DEFAULT_STEP_HEIGHT
                       ) -> dict[Side, SwingFootTrajectory]:
    """Both feet's trajectories, keyed by Side."""
    return {side: SwingFootTrajectory(plan, side, step_height) for side in Side}


@dataclass
class FootState:
    """One foot's sole frame in world at one time (SI units)."""

    position: np.ndarray  # (3,) [m]
    yaw: float  # [rad]
    velocity: np.ndarray  # (3,) [m/s]
    yaw_rate: float  # [rad/s]


@functools.lru_cache(maxsize=16)
def _cached_trajectory(plan: FootstepPlan, side: Side, step_height: float):
    return SwingFootTrajectory(plan, side, step_height)


def foot_state(plan: FootstepPlan, side: Side, t: float,
               step_height: float = DEFAULT_STEP_HEIGHT) -> FootState:
    """The pose and velocity of `side`'s sole at time t [s] (trajectories are cached)."""
    side = _checked_side(plan, side)
    return _cached_trajectory(plan, side, float(step_height)).state_at(t)
