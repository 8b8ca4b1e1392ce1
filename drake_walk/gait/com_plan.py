"""The exact ZMP and CoM of any footstep plan (paper Sec. III generalised, Eq. 1-13).

Each timeline phase of a FootstepPlan is one segment [t_k, t_k + h_k) on which the ZMP
p is linear in time and the CoM, per horizontal axis, is

    c(t) = p(t) + a_k cosh(w (t - t_k)) + b_k sinh(w (t - t_k)),   w = sqrt(g / c_z),

an exact solution of cddot = w^2 (c - p) (paper Eq. 1-2) since pddot = 0. Internally the
same term is held as alpha_k exp(-w tau) + beta_k exp(w (tau - h_k)), tau = t - t_k (each
bounded by its coefficient on the segment): a_k = alpha_k + beta_k e^{-w h_k},
b_k = beta_k e^{-w h_k} - alpha_k.

Known values and unknowns per segment (as in the paper):

=================  ==========================  =============================
segment            ZMP                          unknowns
=================  ==========================  =============================
initial stand      initial feet midpoint        none (at rest: a = b = 0)
start shift        midpoint -> free end value   end value, a, b
single support     support sole center          a, b
double support     = CoM (linear, cddot = 0)    its start and end values
stop shift         free start value -> final    start value, a, b
                   feet midpoint
final stand        final feet midpoint          none (at rest)
=================  ==========================  =============================

Rest at the feet midpoint at the start of the start shift and at the end of the stop
shift, and continuity of c and cdot at every boundary in between, give exactly as many
linear equations as unknowns (4 n + 4 per axis for n steps). Interior double supports
are the paper's (ZMP = CoM, linear), so in the middle of a long straight plan the
solution is the paper's Eq. (4)-(13): deviations from it are the homogeneous modes of
the step map, which decay by the factor ~28 (paper values) per step away from the start
and stop, to round-off within about ten steps.

The square system is solved exactly in O(n) by a sweep over the boundaries in the
divergent/convergent coordinates xi = c + cdot/w, zeta = c - cdot/w: every segment maps
(zeta_in, xi_out) to (zeta_out, xi_in) by a contraction (entries e^{-w h}, or
[[1, r], [r, 1]] / (1 + r) with r = w h / 2 for a ZMP = CoM double support), so a forward
pass that keeps zeta_b = F_b xi_b + g_b and a backward pass xi_b = P_b xi_{b+1} + q_b are
stable for any number of steps (x and y ride together as the real and imaginary parts of
complex offsets). `continuity_system` assembles the same system densely; the tests check
that the sweep solves it and matches np.linalg.solve, and `condition_number` reports it.

Height: soles above or below z = 0 (stairs, ramps). The desired ZMP is a point p in 3D
whose height p_z is piecewise linear like p_x, p_y: the support sole center's height in
single support, the initial (final) soles' mean height in the stands and at the rest
end of the shifts. The ZMP equation of a point mass with no angular momentum about its
CoM, p_xy = c_xy - (c_z - p_z) cddot_xy / (g + cddot_z), holds with the same
w = sqrt(g / h) in x and y as on flat ground if c_z obeys the same linear ODE as the
horizontal axes,

    cddot_z = w^2 (c_z - (p_z + h)),   h = gait.com_height:

then g + cddot_z = w^2 (c_z - p_z) and the xy equations are exactly cddot = w^2 (c - p)
again. So c_z - h is planned by the same closed form, segment by segment, for the
reference p_z, with the same unknowns (free end of each shift, ZMP = CoM - h in double
support) and rest at both ends: the x and y plans do not depend on the heights at all
(bit for bit), and flat ground (p_z = 0) gives c_z = h exactly. When every ZMP lies on
one plane (a ramp; stairs climbed a tread per step from and to that plane) the
solution is c_z = h + the plane's height under c_xy, Kajita et al. 2001's 3D linear
inverted pendulum; landings in between make the CoM rise and fall ahead of the steps,
each change previewed over about one step.

What it assumes, and where the ZMP is. The robot is a point mass with no angular
momentum about its CoM, and the vertical contact force m w^2 (c_z - p_z) must stay
positive (`ZmpComPlan.min_vertical_force_ratio`). In single support p is the support
sole's center, on its surface (a tilted sole too). In double support c is linear in all
three axes, so the contact force is m g, vertical: the force line is the vertical
through p_xy = c_xy and the point at height p_z = c_z - h is only a label on it; what
the contacts need is that this vertical meets the convex hull of the two soles, i.e.
p_xy inside the hull's horizontal projection, the same condition as on flat ground. In
the shifts the force line is not vertical and p_z ramps from the soles' mean height to
the free value that starts (stops) the vertical motion at rest: it is on the soles only
if the plan's heights do not change within about a step of its start (stop); otherwise
the line crosses the soles' plane within |Delta p_z| |c_xy - p_xy| / (c_z - p_z) of p_xy
(0.2 mm for a 0.12 m step right after the start; 0.3 um after one flat step: the
influence of a height change decays ~28x per step, like x's).
"""

import bisect
import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import FootstepPlan, PhaseKind, SupportPhase
from drake_walk.gait.parameters import GaitParameters, natural_frequency

_STANDS = (PhaseKind.INITIAL_STAND, PhaseKind.FINAL_STAND)

# Which of a segment's 4 parameters (p0, p1, alpha, beta) are unknowns.
_FREE = {
    PhaseKind.INITIAL_STAND: (False, False, False, False),
    PhaseKind.START_SHIFT: (False, True, True, True),
    PhaseKind.SINGLE_SUPPORT: (False, False, True, True),
    PhaseKind.DOUBLE_SUPPORT: (True, True, False, False),
    PhaseKind.STOP_SHIFT: (True, False, True, True),
    PhaseKind.FINAL_STAND: (False, False, False, False),
}

# The fast path keeps a segment's kind as a small int (an index into _KINDS) so that no
# per-segment Python objects are made; ZmpComPlan turns them into PhaseKind on demand.
_KINDS = (PhaseKind.INITIAL_STAND, PhaseKind.START_SHIFT, PhaseKind.SINGLE_SUPPORT,
          PhaseKind.DOUBLE_SUPPORT, PhaseKind.STOP_SHIFT, PhaseKind.FINAL_STAND)
_KIND_CODE = {kind: code for code, kind in enumerate(_KINDS)}
_IS, _START, _SS, _DS, _STOP, _FS = range(6)


@dataclass
class PlanSample:
    """The plan at one time: ZMP (x, y) [m] and its height p_z [m], CoM, its velocity
    and acceleration (3)."""

    zmp: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    support_phase: int
    zmp_height: float = 0.0  # p_z [m]


@dataclass(frozen=True)
class ComSegment:
    """One segment of the plan (arrays are (x, y) in world)."""

    kind: PhaseKind
    t_start: float  # [s]
    t_end: float  # [s]
    support: SupportPhase
    zmp_start: np.ndarray  # (2,) [m]
    zmp_end: np.ndarray  # (2,) [m]
    a: np.ndarray  # (2,) [m], cosh coefficient
    b: np.ndarray  # (2,) [m], sinh coefficient
    # The vertical: p_z at the ends and the cosh/sinh coefficients of c_z - h - p_z.
    zmp_height_start: float = 0.0  # [m]
    zmp_height_end: float = 0.0  # [m]
    a_z: float = 0.0  # [m]
    b_z: float = 0.0  # [m]


class ZmpComPlan:
    """Piecewise closed-form ZMP and CoM of a footstep plan; evaluate with arrays of t.

    Built by plan_zmp_and_com. Times outside [0, duration] are clamped (the robot is at
    rest there). A scalar t (float or int) takes a scalar path (no array broadcasting)
    in zmp/com/com_velocity/com_acceleration and sample; the results are the same.

    `height` holds the vertical plan, (p0, p1, alpha, beta) of the ZMP height p_z and of
    c_z - h, (S,) arrays each (module docstring); None is flat ground (p_z = 0, c_z = h).
    """

    def __init__(self, plan: FootstepPlan, omega: float, com_height: float,
                 starts: np.ndarray, durations: np.ndarray, kinds, supports,
                 p0: np.ndarray, p1: np.ndarray, alpha: np.ndarray, beta: np.ndarray,
                 height=None):
        codes = np.array([_KIND_CODE[PhaseKind(kind)] for kind in kinds], dtype=np.intp)
        self._init(plan, omega, com_height, np.asarray(starts, dtype=float),
                   np.asarray(durations, dtype=float), codes, supports, p0, p1, alpha, beta,
                   height)

    @classmethod
    def _from_arrays(cls, plan, omega, com_height, starts, durations, kind_codes,
                     supports, p0, p1, alpha, beta, height=None) -> "ZmpComPlan":
        """The fast constructor: kinds as _KINDS indices (no PhaseKind per segment)."""
        self = cls.__new__(cls)
        self._init(plan, omega, com_height, starts, durations, kind_codes, supports,
                   p0, p1, alpha, beta, height)
        return self

    def _init(self, plan, omega, com_height, starts, durations, kind_codes, supports,
              p0, p1, alpha, beta, height=None):
        self.plan = plan
        self.omega = float(omega)
        self.com_height = float(com_height)
        self._starts = starts
        self._h = durations
        self._kind_codes = kind_codes
        self._supports = np.asarray(supports, dtype=int)
        self._p0, self._p1 = p0, p1  # (S, 2)
        self._alpha, self._beta = alpha, beta  # (S, 2)
        self._slope = (p1 - p0) / durations[:, None]
        self.duration = float(starts[-1] + durations[-1])
        # Flat plans keep the constant-height code paths (and their cost) exactly.
        self.flat = height is None
        if height is None:
            zero = np.zeros(len(durations))
            height = (zero, zero, zero, zero)
        self._z0, self._z1, self._z_alpha, self._z_beta = (
            np.asarray(v, dtype=float) for v in height)
        self._z_slope = (self._z1 - self._z0) / durations
        # Built on first use: the per-segment objects, and the per-segment Python-float
        # rows of the scalar path (planning itself needs neither).
        self._segments = None
        self._kinds_tuple = None
        self._starts_list = None
        self._rows = None
        # (time, PlanSample) of the last `sample`: the ZMP and CoM planners of one
        # diagram share the plan and sample it at the same times.
        self._last_sample = (None, None)

    @property
    def _kinds(self) -> tuple:
        if self._kinds_tuple is None:
            self._kinds_tuple = tuple(_KINDS[c] for c in self._kind_codes.tolist())
        return self._kinds_tuple

    @property
    def segments(self) -> tuple[ComSegment, ...]:
        """The segments in time order, with the cosh/sinh coefficients a_k, b_k."""
        if self._segments is None:
            E = np.exp(-self.omega * self._h)[:, None]
            a = self._alpha + self._beta * E
            b = self._beta * E - self._alpha
            a_z = self._z_alpha + self._z_beta * E[:, 0]
            b_z = self._z_beta * E[:, 0] - self._z_alpha
            kinds = self._kinds
            self._segments = tuple(
                ComSegment(kinds[k], float(self._starts[k]),
                           float(self._starts[k] + self._h[k]),
                           SupportPhase(int(self._supports[k])), self._p0[k].copy(),
                           self._p1[k].copy(), a[k].copy(), b[k].copy(),
                           float(self._z0[k]), float(self._z1[k]), float(a_z[k]),
                           float(b_z[k]))
                for k in range(len(self._h)))
        return self._segments

    @property
    def boundary_times(self) -> np.ndarray:
        """Start times of all segments but the first [s]."""
        return self._starts[1:].copy()

    def parameters(self) -> np.ndarray:
        """(S, 4, 2) array of each segment's (p0, p1, alpha, beta) per axis."""
        return np.stack([self._p0, self._p1, self._alpha, self._beta], axis=1)

    def height_parameters(self) -> np.ndarray:
        """(S, 4) array of each segment's (p0, p1, alpha, beta) of the vertical: p_z and
        c_z - h (zeros on flat ground)."""
        return np.stack([self._z0, self._z1, self._z_alpha, self._z_beta], axis=1)

    def continuity_system(self):
        """The dense square system (A, rhs, free) solved for the unknowns.

        A x = rhs (rhs has columns x, y) where x = parameters().reshape(-1, 2)[free].
        """
        return _continuity_system(self.omega, self._h, self._kinds, self._p0, self._p1)

    def condition_number(self) -> float:
        """2-norm condition number of the square continuity system."""
        A, _, _ = self.continuity_system()
        return float(np.linalg.cond(A)) if A.size else 1.0

    # ----- array evaluation -------------------------------------------------------------

    def _locate(self, t):
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        k = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._h) - 1)
        tau = np.clip(t - self._starts[k], 0.0, self._h[k])[:, None]
        decaying = self._alpha[k] * np.exp(-self.omega * tau)
        growing = self._beta[k] * np.exp(self.omega * (tau - self._h[k][:, None]))
        return k, tau, decaying, growing

    def _locate_z(self, t):
        """Segment index, tau (N,) and the two exponential terms of c_z - h - p_z."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        k = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._h) - 1)
        tau = np.clip(t - self._starts[k], 0.0, self._h[k])
        decaying = self._z_alpha[k] * np.exp(-self.omega * tau)
        growing = self._z_beta[k] * np.exp(self.omega * (tau - self._h[k]))
        return k, tau, decaying, growing

    def zmp_height(self, t) -> np.ndarray:
        """Desired ZMP height p_z (N,) [m] in world."""
        if self.flat:
            return np.zeros(len(np.atleast_1d(np.asarray(t, dtype=float))))
        k, tau, _, _ = self._locate_z(t)
        return self._z0[k] + self._z_slope[k] * tau

    def zmp_3d(self, t) -> np.ndarray:
        """Desired ZMP (N, 3) [m] in world: (x, y) of `zmp` and the height p_z."""
        return np.column_stack([self.zmp(np.atleast_1d(np.asarray(t, dtype=float))),
                                self.zmp_height(t)])

    def min_vertical_force_ratio(self, t) -> float:
        """min over t of (g + cddot_z) / g = w^2 (c_z - p_z) / g: the vertical contact
        force over the weight, which must stay > 0 (the feet only push)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        gap = self.com(t)[:, 2] - self.zmp_height(t)
        return float(gap.min() / self.com_height)  # g = w^2 h

    def zmp(self, t) -> np.ndarray:
        """Desired ZMP (N, 2) [m] in world."""
        if isinstance(t, (float, int)):
            s = self._scalar(t)
            return np.array([[s[0], s[1]]])
        k, tau, _, _ = self._locate(t)
        return self._p0[k] + self._slope[k] * tau

    def com(self, t) -> np.ndarray:
        """Desired CoM (N, 3) [m] in world; z = c_z (the constant h on flat ground)."""
        if isinstance(t, (float, int)):
            s = self._scalar(t)
            return np.array([[s[2], s[3], s[10]]])
        k, tau, dm, dp = self._locate(t)
        xy = self._p0[k] + self._slope[k] * tau + dm + dp
        if self.flat:
            return np.column_stack([xy, np.full(len(k), self.com_height)])
        k, tau, dm, dp = self._locate_z(t)
        z = self.com_height + (self._z0[k] + self._z_slope[k] * tau + dm + dp)
        return np.column_stack([xy, z])

    def com_velocity(self, t) -> np.ndarray:
        """Desired CoM velocity (N, 3) [m/s]; z component 0 on flat ground."""
        if isinstance(t, (float, int)):
            s = self._scalar(t)
            return np.array([[s[4], s[5], s[11]]])
        k, _, dm, dp = self._locate(t)
        xy = self._slope[k] + self.omega * (dp - dm)
        if self.flat:
            return np.column_stack([xy, np.zeros(len(k))])
        k, _, dm, dp = self._locate_z(t)
        return np.column_stack([xy, self._z_slope[k] + self.omega * (dp - dm)])

    def com_acceleration(self, t) -> np.ndarray:
        """Desired CoM acceleration (N, 3) [m/s^2] = w^2 (c - p) in x, y and
        w^2 (c_z - p_z - h) in z (0 on flat ground)."""
        if isinstance(t, (float, int)):
            s = self._scalar(t)
            return np.array([[s[6], s[7], s[12]]])
        k, _, dm, dp = self._locate(t)
        xy = self.omega ** 2 * (dm + dp)
        if self.flat:
            return np.column_stack([xy, np.zeros(len(k))])
        k, _, dm, dp = self._locate_z(t)
        return np.column_stack([xy, self.omega ** 2 * (dm + dp)])

    # ----- scalar evaluation (the per-tick path) ----------------------------------------

    def _scalar(self, t):
        """(zmp x, y, com x, y, velocity x, y, acceleration x, y, support, zmp height,
        com z, velocity z, acceleration z) at one time, in Python floats: the same
        formulas as the array methods, without numpy's per-call overhead on 2-vectors
        (which is what made one sample cost ~20 us)."""
        rows = self._rows
        if rows is None:
            # One row of Python floats per segment: t0, h, p0 (2), slope (2), alpha (2),
            # beta (2), support, then the vertical's p0, slope, alpha, beta. Built once,
            # on the first scalar evaluation.
            rows = self._rows = [
                (*row[:10], int(row[10]), *row[11:]) for row in np.column_stack(
                    [self._starts, self._h, self._p0, self._slope, self._alpha,
                     self._beta, self._supports, self._z0, self._z_slope,
                     self._z_alpha, self._z_beta]).tolist()]
            self._starts_list = self._starts.tolist()
        t = min(max(float(t), 0.0), self.duration)
        k = bisect.bisect_right(self._starts_list, t) - 1
        (t0, h, px, py, sx, sy, ax, ay, bx, by, support,
         pz, sz, az, bz) = rows[k if k > 0 else 0]
        tau = min(max(t - t0, 0.0), h)
        w = self.omega
        em = math.exp(-w * tau)
        ep = math.exp(w * (tau - h))
        dx, dy, gx, gy = ax * em, ay * em, bx * ep, by * ep
        zx, zy = px + sx * tau, py + sy * tau
        w2 = w ** 2
        if self.flat:
            vertical = (0.0, self.com_height, 0.0, 0.0)
        else:
            dz, gz = az * em, bz * ep
            zz = pz + sz * tau
            vertical = (zz, self.com_height + (zz + dz + gz), sz + w * (gz - dz),
                        w2 * (dz + gz))
        return (zx, zy, zx + dx + gx, zy + dy + gy, sx + w * (gx - dx),
                sy + w * (gy - dy), w2 * (dx + gx), w2 * (dy + gy), support, *vertical)

    def sample(self, t: float) -> "PlanSample":
        """Everything the planners output at one time t [s] (the per-tick path of the
        Drake systems: one segment lookup, scalar math, no array broadcasting). The
        sample is shared with the next caller at the same time: do not modify it."""
        last_time, last = self._last_sample
        if t == last_time:
            return last
        zx, zy, cx, cy, vx, vy, ax, ay, support, pz, cz, vz, az = self._scalar(t)
        sample = PlanSample(
            zmp=np.array([zx, zy]),
            com=np.array([cx, cy, cz]),
            com_velocity=np.array([vx, vy, vz]),
            com_acceleration=np.array([ax, ay, az]),
            support_phase=support,
            zmp_height=pz)
        self._last_sample = (t, sample)
        return sample

    def support_phase(self, t) -> np.ndarray:
        """SupportPhase values (0 double, 1 left, 2 right), (N,) ints."""
        k = np.clip(np.searchsorted(self._starts, np.clip(np.atleast_1d(
            np.asarray(t, dtype=float)), 0.0, self.duration), side="right") - 1,
            0, len(self._h) - 1)
        return self._supports[k]


def _continuity_system(w, h, kinds, p0, p1):
    """Dense continuity/rest equations; rows [c_end(k) - c_start(k+1),
    (cdot_end(k) - cdot_start(k+1)) / w], plus rest rows if a stand has been dropped.
    p0, p1: (S, d) known ZMP values, one column per axis (x, y; or the height)."""
    kinds = list(kinds)
    free_real = np.concatenate([_FREE[kind] for kind in kinds])
    h = np.asarray(h, dtype=float)
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    # A dropped (zero-length) stand still imposes rest: add a unit-length phantom stand
    # (it owns no unknowns, so the columns of A are those of the real segments).
    if kinds[0] != PhaseKind.INITIAL_STAND:
        kinds, h = [PhaseKind.INITIAL_STAND] + kinds, np.r_[1.0, h]
        p0, p1 = np.vstack([p0[:1], p0]), np.vstack([p0[:1], p1])
    if kinds[-1] != PhaseKind.FINAL_STAND:
        kinds, h = kinds + [PhaseKind.FINAL_STAND], np.r_[h, 1.0]
        p0, p1 = np.vstack([p0, p1[-1:]]), np.vstack([p1, p1[-1:]])
    S = len(h)
    E = np.exp(-w * h)
    r = 1.0 / (w * h)
    one, zero = np.ones(S), np.zeros(S)
    c_end = np.stack([zero, one, E, one], axis=1)
    v_end = np.stack([-r, r, -E, one], axis=1)
    c_start = np.stack([one, zero, one, E], axis=1)
    v_start = np.stack([-r, r, -one, E], axis=1)
    M = np.zeros((2 * (S - 1), 4 * S))
    for k in range(S - 1):
        M[2 * k, 4 * k:4 * k + 8] = np.r_[c_end[k], -c_start[k + 1]]
        M[2 * k + 1, 4 * k:4 * k + 8] = np.r_[v_end[k], -v_start[k + 1]]
    free = np.concatenate([_FREE[kind] for kind in kinds])
    d = p0.shape[1]
    values = np.zeros((S, 4, d))
    values[:, 0], values[:, 1] = p0, p1
    values = values.reshape(-1, d)
    rhs = -M[:, ~free] @ values[~free]
    return M[:, free], rhs, free_real




def _timeline(plan: FootstepPlan):
    """The plan's segments as arrays, built from its timing and steps with numpy.

    Returns starts, durations (S,), kind codes (S,), supports (S,), the number of steps n,
    the feet midpoints mid0, mid1 and the support sole centers (n,) of the single
    supports (complex x + i y). The times are computed with the same floating-point
    operations, in the same order, as FootstepPlan._build_phases (the tests check that
    they equal plan.phases bit for bit): walking the plan's Phase objects one by one
    cost more than the whole solve.

    Timeline (see footsteps.py): [initial stand] start shift, (single, double) x (n - 1),
    single, stop shift, [final stand]; a stand of zero duration is dropped; with no
    steps only the shifts remain between the stands.
    """
    steps = plan.steps
    n = len(steps)
    T, t_d = plan.step_period, plan.double_support_change_time
    d_ss, d_ds = T - 2 * t_d, 2 * t_d
    t_shift = 0.0 + plan.initial_standing_time  # the start shift starts here
    t_first = t_shift + plan.start_shift_time  # the first single support starts here
    first = 1 if plan.initial_standing_time > 0 else 0
    last = 1 if plan.final_standing_time > 0 else 0
    M = 2 * n + 1 if n else 2  # moving segments: the shifts, singles and doubles
    S = first + M + last
    starts, ends = np.empty(S), np.empty(S)
    codes = np.full(S, _DS, dtype=np.intp)
    supports = np.zeros(S, dtype=int)  # SupportPhase.DOUBLE
    if first:
        starts[0], ends[0] = 0.0, t_shift
        codes[0] = _IS
    starts[first], ends[first] = t_shift, t_first
    codes[first] = _START
    t_stop = t_first
    if n:
        ss_start = t_first + np.arange(n) * T  # as _build_phases: t_first + j * T
        ss_end = ss_start + d_ss
        ss = slice(first + 1, first + 2 * n, 2)
        ds = slice(first + 2, first + 2 * n - 1, 2)
        starts[ss], ends[ss] = ss_start, ss_end
        starts[ds], ends[ds] = ss_end[:-1], ss_end[:-1] + d_ds
        codes[ss] = _SS
        sides = np.array([s.side for s in steps], dtype=int)
        supports[ss] = 2 - sides  # the other foot: LEFT (0) swings -> RIGHT (2) supports
        t_stop = float(ss_end[-1])
    t_end = t_stop + plan.stop_shift_time
    stop = first + M - 1
    starts[stop], ends[stop] = t_stop, t_end
    codes[stop] = _STOP
    if last:
        starts[-1], ends[-1] = t_end, t_end + plan.final_standing_time
        codes[-1] = _FS
    # Sides alternate (the plan checks it), so single support j stands on the sole where
    # step j - 1 landed; single support 0 on the initial foot that does not swing first.
    left, right = plan.initial_left, plan.initial_right
    mid0 = complex(0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1]))
    if n:
        xs = [s.x for s in steps]
        ys = [s.y for s in steps]
        stand = right if int(steps[0].side) == 0 else left
        feet = np.array([stand[0]] + xs[:-1]) + 1j * np.array([stand[1]] + ys[:-1])
        # The final feet: the last landing and the sole of the last single support.
        f = complex(feet[-1])
        mid1 = complex(0.5 * (xs[-1] + f.real), 0.5 * (ys[-1] + f.imag))
    else:
        feet = np.empty(0, dtype=complex)
        mid1 = mid0
    return starts, ends - starts, codes, supports, n, mid0, mid1, feet


def _heights(plan: FootstepPlan):
    """The vertical counterpart of _timeline's mid0, mid1, feet: the mean heights of the
    initial and final soles and the support sole's height in each single support, as
    complex numbers with zero imaginary part (so that _solve_sweep takes them as is)."""
    steps = plan.steps
    z_left, z_right = plan.initial_left_surface[0], plan.initial_right_surface[0]
    mid0 = complex(0.5 * (z_left + z_right))
    if not steps:
        return mid0, mid0, np.empty(0, dtype=complex)
    stand = z_right if int(steps[0].side) == 0 else z_left
    feet = np.array([stand] + [s.z for s in steps[:-1]], dtype=complex)
    mid1 = complex(0.5 * (steps[-1].z + feet[-1].real))
    return mid0, mid1, feet


def _solve_sweep(w, h, n, mid0, mid1, feet, p0, p1, alpha, beta):
    """O(n) exact solve of the continuity system (see the module docstring).

    h: (M,) durations of the moving segments (start shift, single and double supports,
    stop shift); feet: (n,) complex sole centers of the single supports. Writes the
    complex (x + i y) p0, p1, alpha, beta of the moving segments into the (M,) arrays
    given.

    Boundary b = 0 .. 2n - 1 ends moving segment b: single support j is segment 2j + 1
    (boundaries 2j -> 2j + 1), double support j is segment 2j + 2 (2j + 1 -> 2j + 2).
    Per segment, in (zeta, xi):
      single support (ZMP f_j, e_j = exp(-w h)): zeta_out = e zeta_in + q, xi_in =
        e xi_out + q, q_j = f_j (1 - e_j);
      double support (ZMP = CoM, r = w h / 2, a = 1 / (1 + r), b = r a):
        [zeta_out, xi_in] = [[a, b], [b, a]] [zeta_in, xi_out].
    The forward elimination zeta_b = F_b xi_b + g_b then gives, per step j,
      F_{2j+1} = e^2 F_{2j},   den_j = 1 - b F_{2j+1},   F_{2j+2} = a^2 F_{2j+1} / den_j + b,
      g_{2j+1} = e g_{2j} + q (1 + e F_{2j}),   g_{2j+2} = (a / den_j) g_{2j+1},
    and the back substitution xi_{2j+1} = P_j xi_{2j+2} + b g_{2j+1} / den_j
    (P_j = a / den_j), xi_{2j} = e_j xi_{2j+1} + q_j.
    F (real) depends on the timing only and g, xi are linear recurrences in it, so only
    three scalar recurrences x <- A_j x + B_j, one iteration per step, run as Python
    loops; every coefficient and every value that follows from them in closed form is
    computed with numpy, over all steps at once. (At these sizes a numpy call costs more
    than the few flops of one iteration, so the loops stay scalar; all F, A, B are
    contractions, so the order of evaluation is the stable one for any n.)
    """
    E = np.exp(-w * h)
    h0, h1, E0, E1 = float(h[0]), float(h[-1]), float(E[0]), float(E[-1])
    # Start shift: rest at mid0; d = p1 - mid0 = kappa (xi_out - mid0);
    # zeta_out = mid0 + kappa (1 - lam) (xi_out - mid0).
    lam0 = (1.0 - E0) / (w * h0)
    kappa0 = E0 / (E0 - lam0)
    F0 = kappa0 * (1.0 - lam0)
    g0 = mid0 * (1.0 - F0)
    # Stop shift: rest at mid1; d' = mid1 - p0 = kappa (zeta_in - mid1);
    # xi_in = mid1 + kappa (1 - lam) (zeta_in - mid1) = G zeta_in + mid1 (1 - G).
    lam1 = (1.0 - E1) / (w * h1)
    kappa1 = E1 / (lam1 - E1)
    G = -kappa1 * (1.0 - lam1)

    if n == 0:  # only the two shifts, one boundary
        xi_first = (G * g0 + mid1 * (1.0 - G)) / (1.0 - G * F0)
        zeta_last = F0 * xi_first + g0
    else:
        e = E[1:2 * n:2]  # single supports
        q = feet * (1.0 - e)
        r = 0.5 * w * h[2:2 * n:2]  # double supports (n - 1)
        a = 1.0 / (1.0 + r)
        b = r * a
        # Loop 1: F at the even boundaries (before each single support).
        F = F0
        F_even = [F0]
        append = F_even.append
        for e2_j, a2_j, b_j in zip((e * e).tolist(), (a * a).tolist(), b.tolist()):
            F_odd = e2_j * F
            F = a2_j * F_odd / (1.0 - b_j * F_odd) + b_j
            append(F)
        F_even = np.array(F_even)
        F_odd = e * e * F_even
        den = 1.0 - b * F_odd[:-1]
        P = a / den
        # Loop 2: g at the even boundaries, g_{2j+2} = P_j e_j g_{2j} + P_j c_j.
        c = q * (1.0 + e * F_even)
        g = g0
        g_even = [g0]
        append = g_even.append
        for A_j, B_j in zip((P * e[:-1]).tolist(), (P * c[:-1]).tolist()):
            g = A_j * g + B_j
            append(g)
        g_even = np.array(g_even)
        g_odd = e * g_even + c
        # Loop 3, backward: xi at the odd boundaries, from the stop shift's
        # xi_{2n-1} = G zeta_{2n-1} + mid1 (1 - G);
        # xi_{2j-1} = P_{j-1} (e_j xi_{2j+1} + q_j) + b_{j-1} g_{2j-1} / den_{j-1}.
        xi = (G * complex(g_odd[-1]) + mid1 * (1.0 - G)) / (1.0 - G * float(F_odd[-1]))
        xi_odd = [xi]
        append = xi_odd.append
        C = (P * e[1:]).tolist()
        D = (P * q[1:] + b * g_odd[:-1] / den).tolist()
        for j in range(n - 2, -1, -1):
            xi = C[j] * xi + D[j]
            append(xi)
        xi_odd = np.array(xi_odd[::-1])
        xi_even = e * xi_odd + q
        zeta_odd = F_odd * xi_odd + g_odd
        zeta_even = F_even * xi_even + g_even
        xi_first, zeta_last = complex(xi_even[0]), complex(zeta_odd[-1])
        # Single supports: ZMP at the sole center; cosh/sinh parts from the boundaries.
        p0[1:2 * n:2] = p1[1:2 * n:2] = feet
        alpha[1:2 * n:2] = 0.5 * (zeta_even - feet)
        beta[1:2 * n:2] = 0.5 * (xi_odd - feet)
        # Double supports: ZMP = CoM = (zeta + xi) / 2 at their boundaries, linear.
        p0[2:2 * n:2] = 0.5 * (zeta_odd[:-1] + xi_odd[:-1])
        p1[2:2 * n:2] = 0.5 * (zeta_even[1:] + xi_even[1:])
    # The shifts: linear ZMP ramps, m_w = slope / w.
    end = mid0 + kappa0 * (xi_first - mid0)
    m_w = (end - mid0) / (w * h0)
    p0[0], p1[0] = mid0, end
    alpha[0], beta[0] = 0.5 * m_w, 0.5 * (xi_first - end - m_w)
    start = mid1 - kappa1 * (zeta_last - mid1)
    m_w = (mid1 - start) / (w * h1)
    p0[-1], p1[-1] = start, mid1
    alpha[-1], beta[-1] = 0.5 * (zeta_last - start + m_w), -0.5 * m_w


def _xy(z: np.ndarray) -> np.ndarray:
    """(S,) contiguous complex x + i y -> (S, 2) real, a view (complex128 is (re, im))."""
    return z.view(np.float64).reshape(-1, 2)


def _from_phases(plan: FootstepPlan):
    """The segments of the dense check, read from plan.phases one by one (independent of
    the vectorised _timeline): starts, durations, kinds, supports, known p0, p1 (S, 2)."""
    phases = plan.phases
    S = len(phases)
    starts = np.array([p.t_start for p in phases])
    h = np.array([p.t_end - p.t_start for p in phases])
    kinds = [p.kind for p in phases]
    supports = [int(p.support) for p in phases]
    # Known ZMP values (p0, p1) per segment; unknown ones are placeholders (0).
    mid0, mid1 = plan.initial_midpoint(), plan.final_midpoint()
    known_p0, known_p1 = np.zeros((S, 2)), np.zeros((S, 2))
    feet = {0: np.array(plan.initial_left[:2]), 1: np.array(plan.initial_right[:2])}
    for k, ph in enumerate(phases):
        if ph.kind in (PhaseKind.INITIAL_STAND, PhaseKind.START_SHIFT):
            known_p0[k] = mid0
            known_p1[k] = mid0
        elif ph.kind in (PhaseKind.STOP_SHIFT, PhaseKind.FINAL_STAND):
            known_p0[k] = mid1
            known_p1[k] = mid1
        elif ph.kind == PhaseKind.SINGLE_SUPPORT:
            step = plan.steps[ph.step_index]
            known_p0[k] = known_p1[k] = feet[int(step.side.other())]  # support sole center
            feet[int(step.side)] = np.array([step.x, step.y])  # lands at the phase end
    return starts, h, kinds, supports, known_p0, known_p1


def _known_heights(plan: FootstepPlan) -> np.ndarray:
    """(S, 1) known ZMP heights of the dense check (placeholders where unknown), read
    from plan.phases one by one like _from_phases."""
    phases = plan.phases
    known = np.zeros((len(phases), 1))
    z = {0: plan.initial_left_surface[0], 1: plan.initial_right_surface[0]}
    mid0, mid1 = plan.initial_midpoint_height(), plan.final_midpoint_height()
    for k, ph in enumerate(phases):
        if ph.kind in (PhaseKind.INITIAL_STAND, PhaseKind.START_SHIFT):
            known[k] = mid0
        elif ph.kind in (PhaseKind.STOP_SHIFT, PhaseKind.FINAL_STAND):
            known[k] = mid1
        elif ph.kind == PhaseKind.SINGLE_SUPPORT:
            step = plan.steps[ph.step_index]
            known[k] = z[int(step.side.other())]
            z[int(step.side)] = step.z
    return known


def plan_zmp_and_com(plan: FootstepPlan, gait: GaitParameters,
                     method: str = "sweep") -> ZmpComPlan:
    """Solves the ZMP/CoM of `plan` exactly (see the module docstring).

    The timing (T, t_d and the stand/shift durations) comes from the plan; the gait
    supplies the CoM height h above the ZMP, hence w = sqrt(g / h). method "sweep"
    (default) is the O(n) solve on segment arrays built with numpy; "dense" reads
    plan.phases one by one, assembles the square system and calls np.linalg.solve (same
    solution to round-off; kept as an independent cross-check).

    Soles above or below z = 0 (Footstep.z and the plan's initial surfaces) give a plan
    whose ZMP and CoM go up and down with them, c_z = h + (the same closed form for the
    ZMP height), see the module docstring; a flat plan (`FootstepPlan.is_flat`) has
    c_z = h and is the same plan, bit for bit, as before heights existed.
    """
    if not isinstance(plan, FootstepPlan):
        raise InputError(f"plan = {plan!r}: must be a FootstepPlan")
    if method not in ("sweep", "dense"):
        raise InputError(f"method = {method!r}: must be 'sweep' or 'dense'")
    gait.validate()
    w = natural_frequency(gait.com_height)

    if method == "sweep":
        starts, h, codes, supports, n, mid0, mid1, feet = _timeline(plan)
        S = len(h)
        first = 1 if codes[0] == _IS else 0
        last = 1 if codes[-1] == _FS else 0
        # One (4, S) complex array holds p0, p1, alpha, beta (x + i y); its rows are
        # viewed as (S, 2) real arrays without a copy.
        values = np.zeros((4, S), dtype=complex)
        moving = slice(first, S - last)
        _solve_sweep(w, h[moving], n, mid0, mid1, feet,
                     *(values[i, moving] for i in range(4)))
        if first:
            values[:2, 0] = mid0  # the stands: at rest over the midpoints
        if last:
            values[:2, -1] = mid1
        if not np.isfinite(values).all():
            raise InputError("plan: the ZMP/CoM solution is not finite; check the durations")
        p0, p1, alpha, beta = (_xy(values[i]) for i in range(4))
        height = None
        if not plan.is_flat:
            # The same sweep (real data in complex numbers) for the height: the timing,
            # hence every coefficient, is the one of x and y.
            z_mid0, z_mid1, z_feet = _heights(plan)
            z_values = np.zeros((4, S), dtype=complex)
            _solve_sweep(w, h[moving], n, z_mid0, z_mid1, z_feet,
                         *(z_values[i, moving] for i in range(4)))
            if first:
                z_values[:2, 0] = z_mid0
            if last:
                z_values[:2, -1] = z_mid1
            height = tuple(np.ascontiguousarray(z_values[i].real) for i in range(4))
            if not all(np.isfinite(v).all() for v in height):
                raise InputError("plan: the CoM height solution is not finite; check the "
                                 "durations")
    else:
        starts, h, kinds, supports, known_p0, known_p1 = _from_phases(plan)
        S = len(h)
        codes = np.array([_KIND_CODE[kind] for kind in kinds], dtype=np.intp)
        A, rhs, free = _continuity_system(w, h, kinds, known_p0, known_p1)
        try:
            x = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            raise InputError("plan timeline: the ZMP/CoM continuity system is singular")
        values = np.stack([known_p0, known_p1, np.zeros((S, 2)), np.zeros((S, 2))], axis=1)
        flat = values.reshape(-1, 2)
        flat[free] = x
        params = p0, p1, alpha, beta = tuple(
            np.ascontiguousarray(values[:, i]) for i in range(4))
        if not all(np.isfinite(v).all() for v in params):
            raise InputError("plan: the ZMP/CoM solution is not finite; check the durations")
        height = None
        if not plan.is_flat:
            known = _known_heights(plan)
            A, rhs, free = _continuity_system(w, h, kinds, known, known)
            z_values = np.stack([known, known, np.zeros((S, 1)), np.zeros((S, 1))],
                                axis=1).reshape(-1)
            z_values[free] = np.linalg.solve(A, rhs)[:, 0]
            height = tuple(np.ascontiguousarray(z_values.reshape(S, 4)[:, i])
                           for i in range(4))
    return ZmpComPlan._from_arrays(plan, w, gait.com_height, starts, h, codes,
                                   np.asarray(supports, dtype=int), p0, p1, alpha, beta,
                                   height)
