"""Footsteps from a walk command: forward and lateral speed and yaw rate, within limits.

A walk command u = (forward [m/s], lateral [m/s], yaw_rate [rad/s]) is a twist of the
robot's path frame, expressed in that frame. Its integral is the reference pose R(t)
(x, y, heading) in world: `integrate_pose` integrates a constant command exactly (an
arc).

Footsteps track R. The step that lifts off at t_k lands at the reference pose at its
liftoff, Q_k = R(t_k), offset sideways by the half stance width; the steps after it
(a preview) at R predicted with the present command, one step period T apart, then a
closing step brings the other foot beside the last one, so every plan ends with the
feet side by side. In a straight walk this is `straight_walk`'s pattern exactly: the
first step from standing lands at R(t_c + T/2) = u T / 2 = B, the next ones 2B = u T
apart. Sideways, the stance widens by |lateral| T / 2 on each side, so the leading foot
steps out by 2 |lateral| T and the trailing foot closes back to the nominal width 2A
(the feet never come closer than 2A).

Limits (`StepLimits.for_robot`, from the robot's soles and the gait): a forward step
of at most max(2|B|, sole length), a backward step of half that, an outward step of at
most the sole width, a turn per step that keeps the soles' inner corners
`clearance` apart at the nominal width; commands are clipped to them
(`StepLimits.clip`). Because each landing sits at R at its liftoff and R integrates the
clipped command, consecutive landings are at most one step's limit apart. No leg
crossing: a landing whose sole would come within `clearance` of the line through the
other sole's inner edge is moved outward (`separate_feet`).
"""

import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import MAX_FOOT_YAW_CHANGE, Footstep, Side
from drake_walk.gait.parameters import GaitParameters

# A landing closer than this to where its foot already is counts as a step in place.
IN_PLACE_TOLERANCE = 1e-6  # [m, rad]


def integrate_pose(pose, command, duration: float) -> np.ndarray:
    """The path pose (x, y, heading) after `duration` [s] of a constant command (forward,
    lateral [m/s], yaw rate [rad/s] in the path frame), exactly (an arc)."""
    x, y, th = (float(v) for v in pose)
    vx, vy, wz = (float(v) for v in command)
    dth = wz * duration
    if abs(dth) > 1e-9:
        s, c = math.sin(dth), math.cos(dth)
        dx = (vx * s - vy * (1.0 - c)) / wz
        dy = (vx * (1.0 - c) + vy * s) / wz
    else:  # the series of the above, to second order in dth
        dx = (vx - 0.5 * vy * dth) * duration
        dy = (vy + 0.5 * vx * dth) * duration
    ct, st = math.cos(th), math.sin(th)
    return np.array([x + ct * dx - st * dy, y + st * dx + ct * dy, th + dth])


def sole_corners_in(frame_pose, pose, length: float, width: float) -> np.ndarray:
    """The 4 corners (4, 2) of a sole rectangle at `pose`, in the frame `frame_pose`."""
    # Scalar math: four corners are cheaper in Python floats than in numpy calls
    # (this runs a few times per replan).
    x, y, th = (float(v) for v in pose)
    fx, fy, fth = (float(v) for v in frame_pose)
    c, s = math.cos(th - fth), math.sin(th - fth)
    cf, sf = math.cos(fth), math.sin(fth)
    dx, dy = x - fx, y - fy
    ox, oy = cf * dx + sf * dy, -sf * dx + cf * dy  # the sole center in the frame
    hl, hw = 0.5 * length, 0.5 * width
    return np.array([[ox + c * u - s * v, oy + s * u + c * v]
                     for u, v in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))])


@dataclass(frozen=True)
class StepLimits:
    """What one step may do (path frame) and the soles' size and clearance [m, rad]."""

    max_forward_step: float
    max_backward_step: float
    max_lateral_step: float  # outward step of the leading foot beyond the nominal width
    max_yaw_step: float
    sole_length: float
    sole_width: float
    half_stance_width: float  # A
    clearance: float = 0.02  # between a landing and the other sole's inner edge

    @classmethod
    def for_robot(cls, sole_sizes, gait: GaitParameters,
                  clearance: float = 0.02) -> "StepLimits":
        """The limits of a robot with soles `sole_sizes` ((length, width) pairs or
        objects with .length and .width, left and right) walking `gait`."""
        gait.validate()
        sizes = [(s.length, s.width) if hasattr(s, "length") else tuple(s)
                 for s in sole_sizes]
        length = max(size[0] for size in sizes)
        width = max(size[1] for size in sizes)
        A = gait.half_step_width
        if 2 * A - width < 2 * clearance:
            raise InputError(
                f"gait.half_step_width = {A!r}: the soles ({width:g} m wide) need a "
                f"stance width 2A >= {width + 2 * clearance:g} m to step without touching")
        forward = max(2 * abs(gait.half_step_length), length)
        # The largest relative yaw of the feet at the nominal width that keeps the inner
        # corners `clearance` apart (bisection; the corner distance falls with yaw).
        def gap(yaw):
            corners = sole_corners_in((0.0, 0.0, 0.0), (0.0, 2 * A, yaw), length, width)
            return corners[:, 1].min() - width / 2 - clearance

        low, high = 0.0, MAX_FOOT_YAW_CHANGE / 2
        if gap(high) < 0:
            for _ in range(60):
                mid = 0.5 * (low + high)
                low, high = (mid, high) if gap(mid) >= 0 else (low, mid)
        else:
            low = high
        return cls(max_forward_step=forward, max_backward_step=forward / 2,
                   max_lateral_step=width, max_yaw_step=low, sole_length=length,
                   sole_width=width, half_stance_width=A, clearance=clearance)

    def command_bounds(self, step_period: float) -> np.ndarray:
        """The command's bounds (2, 3): rows lower and upper; columns forward [m/s],
        lateral [m/s], yaw rate [rad/s] (one step's limit per step period; a sideways
        stride is two steps)."""
        T = step_period
        return np.array([
            [-self.max_backward_step / T, -self.max_lateral_step / (2 * T),
             -self.max_yaw_step / T],
            [self.max_forward_step / T, self.max_lateral_step / (2 * T),
             self.max_yaw_step / T]])

    def clip(self, command, step_period: float) -> np.ndarray:
        """The command (forward, lateral, yaw_rate) clipped to the limits; non-finite
        entries become 0 (a robot does not walk on a NaN)."""
        T = step_period
        # Scalar math: this runs every control tick.
        highs = (self.max_forward_step / T, self.max_lateral_step / (2 * T),
                 self.max_yaw_step / T)
        lows = (-self.max_backward_step / T, -highs[1], -highs[2])
        out = []
        for value, low, high in zip(command, lows, highs):
            value = float(value)
            out.append(min(max(value, low), high) if math.isfinite(value) else 0.0)
        return np.array(out)


def separate_feet(landing, other_pose, side: Side, limits: StepLimits) -> np.ndarray:
    """`landing` (x, y, yaw), moved outward (along the other sole's lateral axis) until
    its sole is `clearance` outside the other sole's inner edge: no leg crossing."""
    sign = 1.0 if side == Side.LEFT else -1.0
    corners = sole_corners_in(other_pose, landing, limits.sole_length, limits.sole_width)
    deficit = limits.sole_width / 2 + limits.clearance - (sign * corners[:, 1]).min()
    if deficit <= 0:
        return np.asarray(landing, dtype=float)
    th = other_pose[2]
    return np.array([landing[0] - sign * deficit * math.sin(th),
                     landing[1] + sign * deficit * math.cos(th), landing[2]])


def foot_on_path(path_pose, side: Side, half_width: float) -> np.ndarray:
    """A sole pose `half_width` to the side of a path pose (x, y, heading)."""
    x, y, th = path_pose
    s = half_width if side == Side.LEFT else -half_width
    return np.array([x - s * math.sin(th), y + s * math.cos(th), th])


def steps_ahead(feet: dict, first_swing: Side, reference, command, first_time: float,
                reference_time: float, step_period: float, limits: StepLimits,
                preview_steps: int = 2) -> list[Footstep]:
    """The footsteps ahead: landings at the reference path (see the module docstring).

    feet: each foot's current footprint (x, y, yaw) by Side; first_swing: the foot that
    lifts off next, at first_time [s]; reference: R at reference_time [s]; command: the
    (clipped) walk command, held. Returns preview_steps steps (alternating sides) at
    R(first_time + k T), then a closing step beside the last one; steps at the end that
    would not move their foot are dropped (at least one step is kept).
    """
    if preview_steps < 1:
        raise InputError(f"preview_steps = {preview_steps!r}: must be >= 1")
    u = np.asarray(command, dtype=float)
    A = limits.half_stance_width
    widened = A + 0.5 * abs(u[1]) * step_period
    feet = {side: np.asarray(pose, dtype=float) for side, pose in feet.items()}
    steps = []
    in_place = []
    side = first_swing
    path = None
    for k in range(preview_steps + 1):
        closing = k == preview_steps
        if not closing:
            path = integrate_pose(reference, u, first_time + k * step_period
                                  - reference_time)
        landing = foot_on_path(path, side, A if closing else widened)
        landing = separate_feet(landing, feet[side.other()], side, limits)
        in_place.append(bool(np.abs(landing - feet[side]).max() <= IN_PLACE_TOLERANCE))
        feet[side] = landing
        steps.append(Footstep(side, *(float(v) for v in landing)))
        side = side.other()
    while len(steps) > 1 and in_place[len(steps) - 1]:
        steps.pop()
    return steps


def first_swing_for(command) -> Side:
    """The foot that starts a walk from standing: the one on the side the command
    moves or turns to (left if neither)."""
    _, lateral, yaw_rate = (float(v) for v in command)
    if lateral != 0.0:
        return Side.LEFT if lateral > 0 else Side.RIGHT
    if yaw_rate != 0.0:
        return Side.LEFT if yaw_rate > 0 else Side.RIGHT
    return Side.LEFT
