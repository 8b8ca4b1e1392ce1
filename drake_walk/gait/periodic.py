"""The paper's periodic gait (Sec. III, Eq. 4-13): ZMP and CoM in closed form.

The steady walk of the paper, exactly as Eq. (4)-(13) give it: the offsets K_x, K_y of
the CoM at the support changes, and the periodic ZMP and CoM of every period. The start
and stop at rest, and any other footstep plan, are drake_walk.gait.com_plan's.
"""

import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GaitParameters, natural_frequency


def _tanh_half_single(gait: GaitParameters, omega: float) -> float:
    return math.tanh(omega * (gait.step_period / 2 - gait.double_support_change_time))


def sagittal_offset(gait: GaitParameters) -> float:
    """K_x [m] of paper Eq. (8): the CoM (= ZMP) x at the end of the first double support.

    K_x = B t_d w / (t_d w + tanh(w (T/2 - t_d))); 0.029405 m with the paper's values.
    """
    gait.validate()
    w = natural_frequency(gait.com_height)
    t_d, B = gait.double_support_change_time, gait.half_step_length
    return B * t_d * w / (t_d * w + _tanh_half_single(gait, w))


def lateral_offset(gait: GaitParameters) -> float:
    """K_y [m] of paper Eq. (13): the CoM (= ZMP) y at the end of the first double support.

    K_y = A t_d w tanh(w (T/2 - t_d)) / (1 + t_d w tanh(w (T/2 - t_d))); 0.022977 m with
    the paper's values.
    """
    gait.validate()
    w = natural_frequency(gait.com_height)
    t_d, A = gait.double_support_change_time, gait.half_step_width
    th = _tanh_half_single(gait, w)
    return A * t_d * w * th / (1 + t_d * w * th)


@dataclass
class PeriodicSample:
    """Samples of the paper's periodic ZMP/CoM trajectories (columns x, y), SI units."""

    t: np.ndarray  # (N,) [s]
    zmp: np.ndarray  # (N, 2) [m]
    com: np.ndarray  # (N, 2) [m]
    com_velocity: np.ndarray  # (N, 2) [m/s]
    com_acceleration: np.ndarray  # (N, 2) [m/s^2]


def _one_axis_period(tau, t_d, T, w, K, C1, C2, support, end_value, end_slope_sign):
    """Eq. (4)-(7) / (9)-(12) on one period, local time tau in [0, T).

    Double support at the start: c = p = (K/t_d) tau. Single support: p = support,
    c = C1 cosh + C2 sinh + support. Double support at the end: c = p linear with slope
    end_slope_sign * K/t_d, reaching end_value at tau = T.
    """
    c = np.empty_like(tau)
    v = np.empty_like(tau)
    a = np.zeros_like(tau)
    p = np.empty_like(tau)
    first = tau < t_d
    last = tau >= T - t_d
    single = ~(first | last)
    c[first] = (K / t_d) * tau[first]
    v[first] = K / t_d
    s = tau[single] - t_d
    ch, sh = np.cosh(w * s), np.sinh(w * s)
    c[single] = C1 * ch + C2 * sh + support
    v[single] = w * (C1 * sh + C2 * ch)
    a[single] = w * w * (C1 * ch + C2 * sh)
    p[single] = support
    slope = end_slope_sign * K / t_d
    c[last] = end_value + slope * (tau[last] - T)
    v[last] = slope
    p[first] = c[first]
    p[last] = c[last]
    return p, c, v, a


def periodic_reference(gait: GaitParameters, t: np.ndarray) -> PeriodicSample:
    """The paper's periodic ZMP and CoM (Eq. 4-13) at times t >= 0 [s].

    Period k (kT <= t < (k+1)T): x is Eq. (4)-(8) shifted by 2Bk in x and kT in time
    (support foot at x = (2k+1)B); y is Eq. (9)-(13) times +1 for even k (support at
    y = +A, the left foot) and -1 for odd k. In double support the ZMP equals the CoM
    (linear in time, velocity K/t_d); in single support it is at the support foot, so the
    ZMP jumps at t_d and T - t_d as in the paper's Fig. 2-3.
    """
    gait.validate()
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise InputError("periodic_reference t: must be a 1-D array of finite times >= 0 s")
    T, t_d = gait.step_period, gait.double_support_change_time
    A, B = gait.half_step_width, gait.half_step_length
    w = natural_frequency(gait.com_height)
    Kx, Ky = sagittal_offset(gait), lateral_offset(gait)
    k = np.floor(t / T)
    tau = t - k * T
    # Round-off can leave tau == T; move such samples to the next period.
    wrap = tau >= T
    k[wrap] += 1
    tau[wrap] -= T
    tau = np.clip(tau, 0.0, None)
    px, cx, vx, ax = _one_axis_period(
        tau, t_d, T, w, Kx, Kx - B, Kx / (t_d * w), B, 2 * B, +1.0)
    py, cy, vy, ay = _one_axis_period(
        tau, t_d, T, w, Ky, Ky - A, Ky / (t_d * w), A, 0.0, -1.0)
    shift = 2 * B * k
    sign = np.where(k % 2 == 0, 1.0, -1.0)
    return PeriodicSample(
        t=t,
        zmp=np.column_stack([px + shift, sign * py]),
        com=np.column_stack([cx + shift, sign * cy]),
        com_velocity=np.column_stack([vx, sign * vy]),
        com_acceleration=np.column_stack([ax, sign * ay]),
    )


def periodic_footsteps(gait: GaitParameters, periods: int) -> np.ndarray:
    """Support feet of the periodic gait, (periods, 4) rows (side, x, y, yaw).

    Period k is supported by the foot at x = (2k+1)B, y = +A (side 0 = left) for even k
    and y = -A (side 1 = right) for odd k; yaw is 0.
    """
    gait.validate()
    if isinstance(periods, bool) or not isinstance(periods, (int, np.integer)) or periods < 0:
        raise InputError(f"periods = {periods!r}: must be an integer >= 0")
    k = np.arange(periods, dtype=float)
    side = k % 2  # 0 left (even k), 1 right (odd k)
    x = (2 * k + 1) * gait.half_step_length
    y = np.where(side == 0, 1.0, -1.0) * gait.half_step_width
    return np.column_stack([side, x, y, np.zeros(periods)])
