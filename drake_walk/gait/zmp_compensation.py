"""Exact compensation of the multibody ZMP error in the closed-form CoM plan.

The closed-form planner (`com_plan`) is linear in the ZMP it is given. Given a ZMP
offset delta(t), piecewise linear on a time grid, this module plans the CoM for the
rolling-sphere ZMP

    p_sphere(t) = p_struct(t) + delta(t),

where p_struct has the plan's structure and unknowns (the support sole center in single
support, the free linear ramps of the shifts and double supports), and returns a plan
whose *desired* ZMP is p_struct: with delta = -(multibody ZMP - desired ZMP) the whole
robot's motion puts its ZMP on the desired one (`compensate_multibody_zmp`).

How the offset enters, exactly. On each plan segment k (local time tau in [0, h_k]) the
CoM is

    c = p_lin(tau) + alpha_k e^{-w tau} + beta_k e^{w (tau - h_k)} + c_delta,k(tau),

with c_delta,k the particular solution of cddot = w^2 (c - delta) that starts at rest
(c_delta,k(0) = cdot_delta,k(0) = 0), in closed form on each grid interval. The
unknowns, the rest conditions and the continuity rows of the plan's square system
(`ZmpComPlan.continuity_system`) are unchanged; c_delta,k adds its end values
c_delta,k(h_k), cdot_delta,k(h_k) / w to the right side of the rows of boundary k.
The stands carry no offset (the robot is at rest there), so the compensated CoM still
starts and stops at rest and is C1 everywhere (C2 where the sphere ZMP is continuous).
In a double support the old condition "ZMP = CoM" becomes alpha = beta = 0, i.e.
c = p_struct + c_delta: the desired ZMP there stays linear.

The result is again a ZmpComPlan (so the Drake planner systems take it as is), on the
refined grid, whose segments' ZMP is the sphere ZMP; `CompensatedPlan.zmp` and
`.sample(t).zmp` return the desired ZMP p_struct, `sphere_zmp` the one the CoM is
planned for.

The offset is horizontal: the CoM height plan of a base with soles at heights (com_plan)
is kept as it is, re-expressed on the refined grid (the same function of time).
"""

import bisect
import time
from dataclasses import dataclass, field, replace

import numpy as np

from drake_walk.gait.com_plan import PlanSample, ZmpComPlan
from drake_walk.gait.footsteps import PhaseKind

_STANDS = (PhaseKind.INITIAL_STAND, PhaseKind.FINAL_STAND)


class CompensatedPlan(ZmpComPlan):
    """A ZmpComPlan on a refined grid whose CoM is planned for p_struct + delta.

    zmp / sample(t).zmp: the desired ZMP p_struct (what the whole robot should produce);
    sphere_zmp: p_struct + delta (what the CoM obeys: cddot = w^2 (c - sphere_zmp));
    com, com_velocity, com_acceleration: the CoM plan. `base` is the uncompensated plan,
    `offset_t`, `offset` the ZMP offset delta on its grid.
    """

    def _set_desired(self, desired0, desired1, base, offset_t, offset):
        self._d0, self._d1 = desired0, desired1
        self._d_slope = (desired1 - desired0) / self._h[:, None]
        self._d_rows = None
        self.base = base
        self.offset_t, self.offset = offset_t, offset

    def sphere_zmp(self, t) -> np.ndarray:
        """The rolling-sphere ZMP (N, 2) the CoM is planned for [m]."""
        return ZmpComPlan.zmp(self, np.atleast_1d(np.asarray(t, dtype=float)))

    def zmp(self, t) -> np.ndarray:
        """The desired (whole-robot) ZMP (N, 2) [m]."""
        k, tau, _, _ = self._locate(t)
        return self._d0[k] + self._d_slope[k] * tau

    def _desired_scalar(self, t: float):
        if self._d_rows is None:
            self._d_rows = np.column_stack([self._d0, self._d_slope]).tolist()
            self._scalar(0.0)  # builds _starts_list
        t = min(max(float(t), 0.0), self.duration)
        k = max(bisect.bisect_right(self._starts_list, t) - 1, 0)
        tau = min(max(t - self._starts_list[k], 0.0), float(self._h[k]))
        x0, y0, sx, sy = self._d_rows[k]
        return x0 + sx * tau, y0 + sy * tau

    def sample(self, t: float) -> PlanSample:
        return replace(ZmpComPlan.sample(self, t),
                       zmp=np.array(self._desired_scalar(t)))


def _refined_grid(base: ZmpComPlan, offset_t: np.ndarray):
    """Per base segment, the sorted local grid tau (0, ..., h_k) holding the segment's
    ends and the offset's sample times inside it."""
    grids = []
    for seg in base.segments:
        h = seg.t_end - seg.t_start
        inside = offset_t[(offset_t > seg.t_start + 1e-9) & (offset_t < seg.t_end - 1e-9)]
        grids.append(np.r_[0.0, inside - seg.t_start, h])
    return grids


def _particular(w: float, tau: np.ndarray, d: np.ndarray):
    """c_delta and cdot_delta (complex x + i y) at the grid points tau of one segment, for
    the offset d (complex, linear between grid points), starting at rest."""
    c = np.zeros(len(tau), dtype=complex)
    v = np.zeros(len(tau), dtype=complex)
    h = np.diff(tau)
    slope = np.diff(d) / h
    ch, sh = np.cosh(w * h).tolist(), np.sinh(w * h).tolist()
    ci, vi = 0j, 0j
    dl, sl = d.tolist(), slope.tolist()
    for j in range(len(h)):
        A = ci - dl[j]
        B = (vi - sl[j]) / w
        ci = dl[j + 1] + A * ch[j] + B * sh[j]
        vi = sl[j] + w * (A * sh[j] + B * ch[j])
        c[j + 1], v[j + 1] = ci, vi
    return c, v


def plan_with_zmp_offset(base: ZmpComPlan, offset_t, offset) -> CompensatedPlan:
    """The plan of `base`'s footsteps and timing for the sphere ZMP p_struct + delta
    (module docstring); delta = `offset` (N, 2) [m], linear between the times offset_t
    (N,) [s] (clamped beyond them, zero on the stands)."""
    offset_t = np.asarray(offset_t, dtype=float)
    offset = np.asarray(offset, dtype=float)
    w = base.omega
    segments = base.segments
    grids = _refined_grid(base, offset_t)
    A, rhs, free = base.continuity_system()
    params = base.parameters()  # (S, 4, 2): p0, p1, alpha, beta
    S = len(segments)
    row0 = 0 if segments[0].kind == PhaseKind.INITIAL_STAND else 2  # a phantom stand
    delta = []
    extra = np.zeros_like(rhs)
    for k, (seg, tau) in enumerate(zip(segments, grids)):
        if seg.kind in _STANDS:
            d = np.zeros(len(tau), dtype=complex)
        else:
            dx = np.interp(seg.t_start + tau, offset_t, offset[:, 0])
            dy = np.interp(seg.t_start + tau, offset_t, offset[:, 1])
            d = dx + 1j * dy
        c, v = _particular(w, tau, d)
        delta.append((d, c, v))
        if k < S - 1 or seg.kind != PhaseKind.FINAL_STAND:  # (a phantom stand follows)
            r = row0 + 2 * k
            extra[r] = -c[-1].real, -c[-1].imag
            extra[r + 1] = -v[-1].real / w, -v[-1].imag / w
    x = np.linalg.solve(A, rhs + extra) if A.size else np.zeros((0, 2))
    values = params.reshape(-1, 2).copy()
    values[free] = x
    p0, p1, alpha, beta = (values.reshape(S, 4, 2)[:, i] for i in range(4))

    starts, durations, kinds, supports = [], [], [], []
    sp0, sp1, dp0, dp1, sa, sb = [], [], [], [], [], []
    vertical = [], [], [], []
    z_params = base.height_parameters()
    for k, (seg, tau) in enumerate(zip(segments, grids)):
        if not base.flat:
            # The base's c_z - h on [tau_i, tau_i+1]: the same ZMP line and exponentials,
            # their coefficients moved to the sub-segment's own ends.
            z0, z1, z_alpha, z_beta = z_params[k]
            h_k = seg.t_end - seg.t_start
            line = z0 + (z1 - z0) / h_k * tau
            vertical[0].append(line[:-1])
            vertical[1].append(line[1:])
            vertical[2].append(z_alpha * np.exp(-w * tau[:-1]))
            vertical[3].append(z_beta * np.exp(w * (tau[1:] - h_k)))
        h = seg.t_end - seg.t_start
        P0 = complex(*p0[k])
        slope = (complex(*p1[k]) - P0) / h
        al, be = complex(*alpha[k]), complex(*beta[k])
        d, c_d, v_d = delta[k]
        em, ep = np.exp(-w * tau), np.exp(w * (tau - h))
        lin = P0 + slope * tau  # desired ZMP at the grid points
        com = lin + al * em + be * ep + c_d
        vel = slope + w * (be * ep - al * em) + v_d
        sphere = lin + d
        hh = np.diff(tau)
        s_slope = np.diff(sphere) / hh
        u0 = com[:-1] - sphere[:-1]
        b0 = (vel[:-1] - s_slope) / w
        starts.append(seg.t_start + tau[:-1])
        durations.append(hh)
        kinds += [seg.kind] * len(hh)
        supports.append(np.full(len(hh), int(seg.support)))
        sp0.append(sphere[:-1]), sp1.append(sphere[1:])
        dp0.append(lin[:-1]), dp1.append(lin[1:])
        sa.append(0.5 * (u0 - b0)), sb.append(0.5 * (u0 + b0) * np.exp(w * hh))

    def xy(parts):
        z = np.concatenate(parts)
        return np.column_stack([z.real, z.imag])

    starts = np.concatenate(starts)
    durations = np.concatenate(durations)
    height = None if base.flat else tuple(np.concatenate(v) for v in vertical)
    plan = CompensatedPlan(base.plan, w, base.com_height, starts, durations, kinds,
                           np.concatenate(supports), xy(sp0), xy(sp1), xy(sa), xy(sb),
                           height)
    plan._set_desired(xy(dp0), xy(dp1), base, offset_t, offset)
    return plan


# The multibody error responds to a ZMP offset with the offset plus about 13% of it
# (the resolved motion's angular momentum and CoM height follow the shifted CoM; a
# per-axis secant fit between passes gives 0.10-0.18 on the four bundled robots), so a
# pass that takes delta - e / 1.13 is close to Newton's step: one pass shrinks the error
# ~30x instead of ~6x, and two land within ~0.03 mm (CoM) of what four plain passes
# (relaxation 1) reach.
RELAXATION = 1.0 / 1.13
# A candidate whose CoM plan moves less than this from the last one [m] is not worth an
# evaluation of its multibody motion: the plan is kept (with its evaluated error).
COM_TOLERANCE = 5e-5


@dataclass
class CompensationResult:
    """The compensated plan and how the iteration went."""

    plan: ZmpComPlan  # the last plan (the base plan if no pass was kept)
    base: ZmpComPlan
    t: np.ndarray  # sample times of the multibody motion [s]
    error_before: np.ndarray  # (N, 2) multibody ZMP - desired ZMP of the base plan [m]
    error_after: np.ndarray  # (N, 2) the same for `plan`
    max_errors: list = field(default_factory=list)  # max |error| over both axes, per
    # evaluation: the base plan's, then each candidate's
    passes: int = 0  # compensation passes kept (0: none helped)
    seconds: float = 0.0  # wall time of the whole iteration
    # max |CoM change| [m] of each candidate from the plan before it (over t)
    com_steps: list = field(default_factory=list)
    # why it stopped: "tolerance", "com_tolerance", "max_passes", "no_gain" (a pass
    # did not shrink the error: dropped) or "slow" (shrank it by less than min_ratio)
    stop_reason: str = "max_passes"


def compensate_multibody_zmp(base: ZmpComPlan, multibody_error, max_passes: int = 4,
                             tolerance: float = 2e-4, min_ratio: float = 0.7,
                             relaxation: float = RELAXATION,
                             com_tolerance: float = COM_TOLERANCE) -> CompensationResult:
    """Iterates delta_{n+1} = delta_n - relaxation e_n, e_n = multibody_error(plan_n) (an
    (t, (N, 2)) pair: the whole-robot ZMP of plan_n minus plan_n.zmp(t)), from
    delta_0 = 0.

    Stops after max_passes passes, when max |e| < tolerance [m], when the next
    candidate's CoM plan would move less than com_tolerance [m] from the last one (it is
    then not evaluated), or when a pass shrinks max |e| by less than the factor
    min_ratio (a pass that does not shrink it at all is dropped). The error is linear
    in delta only to first order (the resolved motion changes with the CoM plan), so
    the passes converge geometrically down to the resolution of the multibody error
    itself. relaxation = 1 and com_tolerance = 0 give the plain iteration.
    """
    start = time.perf_counter()
    t, e = multibody_error(base)
    before = e
    plan, delta = base, np.zeros_like(e)
    maxima = [float(np.abs(e).max())]
    steps = []
    passes = 0
    reason = "max_passes"
    for _ in range(max_passes):
        if maxima[-1] < tolerance:
            reason = "tolerance"
            break
        candidate_delta = delta - relaxation * e
        candidate = plan_with_zmp_offset(base, t, candidate_delta)
        step = float(np.abs(candidate.com(t) - plan.com(t)).max())
        steps.append(step)
        if step < com_tolerance:
            reason = "com_tolerance"
            break
        t_new, e_new = multibody_error(candidate)
        m = float(np.abs(e_new).max())
        previous = maxima[-1]
        maxima.append(m)
        if not m < previous:
            reason = "no_gain"
            break
        plan, delta, e, t = candidate, candidate_delta, e_new, t_new
        passes += 1
        if not m < min_ratio * previous:
            reason = "slow"
            break
    return CompensationResult(plan=plan, base=base, t=t, error_before=before,
                              error_after=e, max_errors=maxima, passes=passes,
                              seconds=time.perf_counter() - start, com_steps=steps,
                              stop_reason=reason)
