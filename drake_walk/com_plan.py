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
"""

import bisect
import math
from dataclasses import dataclass

import numpy as np

from drake_walk.errors import InputError
from drake_walk.footsteps import FootstepPlan, PhaseKind, SupportPhase
from drake_walk.gait import GaitParameters, natural_frequency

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


@dataclass
class PlanSample:
    """The plan at one time: ZMP (2) [m], CoM, its velocity and acceleration (3)."""

    zmp: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_acceleration: np.ndarray
    support_phase: int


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


class ZmpComPlan:
    """Piecewise closed-form ZMP and CoM of a footstep plan; evaluate with arrays of t.

    Built by plan_zmp_and_com. Times outside [0, duration] are clamped (the robot is at
    rest there).
    """

    def __init__(self, plan: FootstepPlan, omega: float, com_height: float,
                 starts: np.ndarray, durations: np.ndarray, kinds, supports,
                 p0: np.ndarray, p1: np.ndarray, alpha: np.ndarray, beta: np.ndarray):
        self.plan = plan
        self.omega = float(omega)
        self.com_height = float(com_height)
        self._starts = starts
        self._h = durations
        self._kinds = tuple(kinds)
        self._supports = np.asarray(supports, dtype=int)
        self._p0, self._p1 = p0, p1  # (S, 2)
        self._alpha, self._beta = alpha, beta  # (S, 2)
        self._slope = (p1 - p0) / durations[:, None]
        self._starts_list = [float(x) for x in starts]
        self._h_list = [float(x) for x in durations]
        self.duration = float(starts[-1] + durations[-1])
        self._segments = None

    @property
    def segments(self) -> tuple[ComSegment, ...]:
        """The segments in time order, with the cosh/sinh coefficients a_k, b_k."""
        if self._segments is None:
            E = np.exp(-self.omega * self._h)[:, None]
            a = self._alpha + self._beta * E
            b = self._beta * E - self._alpha
            self._segments = tuple(
                ComSegment(self._kinds[k], float(self._starts[k]),
                           float(self._starts[k] + self._h[k]),
                           SupportPhase(int(self._supports[k])), self._p0[k].copy(),
                           self._p1[k].copy(), a[k].copy(), b[k].copy())
                for k in range(len(self._h)))
        return self._segments

    @property
    def boundary_times(self) -> np.ndarray:
        """Start times of all segments but the first [s]."""
        return self._starts[1:].copy()

    def parameters(self) -> np.ndarray:
        """(S, 4, 2) array of each segment's (p0, p1, alpha, beta) per axis."""
        return np.stack([self._p0, self._p1, self._alpha, self._beta], axis=1)

    def continuity_system(self):
        """The dense square system (A, rhs, free) solved for the unknowns.

        A x = rhs (rhs has columns x, y) where x = parameters().reshape(-1, 2)[free].
        """
        return _continuity_system(self.omega, self._h, self._kinds, self._p0, self._p1)

    def condition_number(self) -> float:
        """2-norm condition number of the square continuity system."""
        A, _, _ = self.continuity_system()
        return float(np.linalg.cond(A)) if A.size else 1.0

    def _locate(self, t):
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        k = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self._h) - 1)
        tau = np.clip(t - self._starts[k], 0.0, self._h[k])[:, None]
        decaying = self._alpha[k] * np.exp(-self.omega * tau)
        growing = self._beta[k] * np.exp(self.omega * (tau - self._h[k][:, None]))
        return k, tau, decaying, growing

    def zmp(self, t) -> np.ndarray:
        """Desired ZMP (N, 2) [m] in world."""
        k, tau, _, _ = self._locate(t)
        return self._p0[k] + self._slope[k] * tau

    def com(self, t) -> np.ndarray:
        """Desired CoM (N, 3) [m] in world; z = c_z."""
        k, tau, dm, dp = self._locate(t)
        xy = self._p0[k] + self._slope[k] * tau + dm + dp
        return np.column_stack([xy, np.full(len(k), self.com_height)])

    def com_velocity(self, t) -> np.ndarray:
        """Desired CoM velocity (N, 3) [m/s]; z component 0."""
        k, _, dm, dp = self._locate(t)
        xy = self._slope[k] + self.omega * (dp - dm)
        return np.column_stack([xy, np.zeros(len(k))])

    def com_acceleration(self, t) -> np.ndarray:
        """Desired CoM acceleration (N, 3) [m/s^2] = w^2 (c - p); z component 0."""
        k, _, dm, dp = self._locate(t)
        xy = self.omega ** 2 * (dm + dp)
        return np.column_stack([xy, np.zeros(len(k))])

    def sample(self, t: float) -> "PlanSample":
        """Everything the planners output at one time t [s] (the per-tick path of the
        Drake systems: one segment lookup, scalar math, no array broadcasting)."""
        t = min(max(float(t), 0.0), self.duration)
        k = min(max(bisect.bisect_right(self._starts_list, t) - 1, 0), len(self._h) - 1)
        tau = min(max(t - self._starts_list[k], 0.0), self._h_list[k])
        decaying = self._alpha[k] * math.exp(-self.omega * tau)
        growing = self._beta[k] * math.exp(self.omega * (tau - self._h_list[k]))
        zmp = self._p0[k] + self._slope[k] * tau
        return PlanSample(
            zmp=zmp,
            com=np.array([*(zmp + decaying + growing), self.com_height]),
            com_velocity=np.array([*(self._slope[k] + self.omega * (growing - decaying)),
                                   0.0]),
            com_acceleration=np.array([*(self.omega ** 2 * (decaying + growing)), 0.0]),
            support_phase=int(self._supports[k]))

    def support_phase(self, t) -> np.ndarray:
        """SupportPhase values (0 double, 1 left, 2 right), (N,) ints."""
        k = np.clip(np.searchsorted(self._starts, np.clip(np.atleast_1d(
            np.asarray(t, dtype=float)), 0.0, self.duration), side="right") - 1,
            0, len(self._h) - 1)
        return self._supports[k]


def _continuity_system(w, h, kinds, p0, p1):
    """Dense continuity/rest equations; rows [c_end(k) - c_start(k+1),
    (cdot_end(k) - cdot_start(k+1)) / w], plus rest rows if a stand has been dropped."""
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
    values = np.zeros((S, 4, 2))
    values[:, 0], values[:, 1] = p0, p1
    values = values.reshape(-1, 2)
    rhs = -M[:, ~free] @ values[~free]
    return M[:, free], rhs, free_real


def _solve_sweep(w, h, kinds, known_p0, known_p1):
    """O(n) exact solve of the continuity system (see the module docstring).

    Returns p0, p1, alpha, beta, each (S, 2).
    """
    S = len(h)
    p0 = known_p0.astype(complex) @ np.array([1.0, 1j])  # x + i y
    p1 = known_p1.astype(complex) @ np.array([1.0, 1j])
    p0, p1 = p0.tolist(), p1.tolist()
    moving = [k for k in range(S) if kinds[k] not in _STANDS]
    first, last = moving[0], moving[-1]
    assert kinds[first] == PhaseKind.START_SHIFT and kinds[last] == PhaseKind.STOP_SHIFT

    def shift_coefficients(hk):
        E = math.exp(-w * hk)
        mu = 1.0 / (w * hk)
        lam = mu * (1.0 - E)
        return E, mu, lam

    # Start shift: rest at mid0; d = p1 - mid0 = kappa (xi_out - mid0);
    # zeta_out = mid0 + kappa (1 - lam) (xi_out - mid0).
    E, mu, lam = shift_coefficients(h[first])
    kappa0 = E / (E - lam)
    mid0 = p0[first]
    F = kappa0 * (1.0 - lam)
    g = mid0 * (1.0 - F)
    Fs, gs, Ps, qs = [F], [g], [], []
    for k in moving[1:-1]:
        if kinds[k] == PhaseKind.SINGLE_SUPPORT:
            E = math.exp(-w * h[k])
            f = p0[k]
            S11, S12, S21, S22 = E, 0.0, 0.0, E
            s1 = s2 = f * (1.0 - E)
        else:  # double support, ZMP = CoM
            r = 0.5 * w * h[k]
            S11 = S22 = 1.0 / (1.0 + r)
            S12 = S21 = r / (1.0 + r)
            s1 = s2 = 0.0
        den = 1.0 - S21 * F
        P = S22 / den
        q = (S21 * g + s2) / den
        g = S11 * (F * q + g) + s1
        F = S11 * F * P + S12
        Ps.append(P)
        qs.append(q)
        Fs.append(F)
        gs.append(g)
    # Stop shift: rest at mid1; d' = mid1 - p0 = kappa (zeta_in - mid1);
    # xi_in = mid1 + kappa (1 - lam) (zeta_in - mid1).
    E, mu, lam = shift_coefficients(h[last])
    kappa1 = E / (lam - E)
    mid1 = p1[last]
    G = -kappa1 * (1.0 - lam)
    hh = mid1 * (1.0 - G)
    xi = (G * g + hh) / (1.0 - G * F)
    n_b = len(Fs)
    xis = [0j] * n_b
    xis[-1] = xi
    for b in range(n_b - 2, -1, -1):
        xis[b] = Ps[b] * xis[b + 1] + qs[b]
    zetas = [Fs[b] * xis[b] + gs[b] for b in range(n_b)]

    alpha = [0j] * S
    beta = [0j] * S
    for i, k in enumerate(moving):
        kind = kinds[k]
        zeta_in = mid0 if i == 0 else zetas[i - 1]
        xi_out = mid1 if i == len(moving) - 1 else xis[i]
        if kind == PhaseKind.START_SHIFT:
            p1[k] = mid0 + kappa0 * (xi_out - mid0)
        elif kind == PhaseKind.STOP_SHIFT:
            p0[k] = mid1 - kappa1 * (zeta_in - mid1)
        elif kind == PhaseKind.DOUBLE_SUPPORT:
            p0[k] = 0.5 * (zeta_in + xis[i - 1])
            p1[k] = 0.5 * (zetas[i] + xi_out)
            continue
        m_w = (p1[k] - p0[k]) / (w * h[k])
        alpha[k] = 0.5 * (zeta_in - p0[k] + m_w)
        beta[k] = 0.5 * (xi_out - p1[k] - m_w)

    def split(values):
        z = np.array(values, dtype=complex)
        return np.column_stack([z.real, z.imag])

    return split(p0), split(p1), split(alpha), split(beta)


def plan_zmp_and_com(plan: FootstepPlan, gait: GaitParameters,
                     method: str = "sweep") -> ZmpComPlan:
    """Solves the ZMP/CoM of `plan` exactly (see the module docstring).

    The timing (T, t_d and the stand/shift durations) comes from the plan; the gait
    supplies the CoM height c_z, hence w = sqrt(g / c_z). method "sweep" (default) is the
    O(n) solve; "dense" assembles the square system and calls np.linalg.solve (same
    solution to round-off; kept as a cross-check).
    """
    if not isinstance(plan, FootstepPlan):
        raise InputError(f"plan = {plan!r}: must be a FootstepPlan")
    if method not in ("sweep", "dense"):
        raise InputError(f"method = {method!r}: must be 'sweep' or 'dense'")
    gait.validate()
    w = natural_frequency(gait.com_height)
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

    if method == "sweep":
        p0, p1, alpha, beta = _solve_sweep(w, h, kinds, known_p0, known_p1)
    else:
        A, rhs, free = _continuity_system(w, h, kinds, known_p0, known_p1)
        try:
            x = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            raise InputError("plan timeline: the ZMP/CoM continuity system is singular")
        values = np.stack([known_p0, known_p1, np.zeros((S, 2)), np.zeros((S, 2))], axis=1)
        flat = values.reshape(-1, 2)
        flat[free] = x
        p0, p1, alpha, beta = (values[:, i] for i in range(4))
    params = np.stack([p0, p1, alpha, beta])
    if not np.all(np.isfinite(params)):
        raise InputError("plan: the ZMP/CoM solution is not finite; check the durations")
    return ZmpComPlan(plan, w, gait.com_height, starts, h, kinds, supports,
                      p0, p1, alpha, beta)
