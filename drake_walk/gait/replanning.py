"""Exact replanning: the ZMP and CoM of new footsteps, from the CoM state of the old plan.

When the footsteps ahead change at a time t_r inside a single support, the plan is
remade over [t_r, end) so that the CoM keeps its planned position and velocity at t_r
(no jump) and still ends at rest over the final feet. The new plan has the segments of
`com_plan` (paper Eq. 1-13: per segment c = p + a cosh + b sinh, exact for a linear ZMP
p), from t_r on: the rest of the current single support, then double and single
supports, the stop shift and the final stand.

Which freedom makes the state consistent. In the divergent/convergent coordinates
xi = c + cdot / w, zeta = c - cdot / w (w = sqrt(g / c_z)) the dynamics cddot =
w^2 (c - p) read xi' = w (xi - p), zeta' = -w (zeta - p). On the segments after the
current one, the chain ending at rest fixes xi at their first boundary t_1 (the end of
the current single support) as an affine function of zeta there, xi(t_1) = A zeta(t_1)
+ B (a backward sweep, stable: every segment contracts, see below). The state at t_r
gives zeta(t_r) and xi(t_r); with the ZMP held at a constant p on the h_0 = t_1 - t_r
that remain of the single support (E = exp(-w h_0)),

    zeta(t_1) = p + E (zeta(t_r) - p),     xi(t_1) = p + (xi(t_r) - p) / E,

and xi(t_1) = A zeta(t_1) + B is one linear equation in p (per axis):

    p = (A E^2 zeta(t_r) + B E - xi(t_r)) / (E - 1 - A E (1 - E)).

So the freedom used is the ZMP's position inside the current support sole for the rest
of the phase: p = f + d, f the sole center, d the offset this equation gives. The
offset is what the change of the footsteps ahead costs the divergent component at t_r,
discounted by exp(-w (time until the change)): a landing moved by D changes the ZMP one
period later and needs |d| ~ D exp(-w T) / (1 - E) (about D / 40 with the paper's
values). `replan_zmp_and_com` returns d; the caller keeps the new plan only if f + d is
inside the sole. Every later segment keeps the paper's ZMP (sole centers in single
support, ZMP = CoM in double support, linear ramps in the shifts), and the plan ends at
rest over the final feet whatever the footsteps are.

The sweep. Per segment, (zeta_in, xi_out) -> (zeta_out, xi_in):
  single support (ZMP f, e = exp(-w h)): zeta_out = e zeta_in + f (1 - e),
    xi_in = e xi_out + f (1 - e); the relation xi = A zeta + B at its end becomes
    A_in = e^2 A_out, B_in = e (A_out f (1 - e) + B_out) + f (1 - e) at its start;
  double support (ZMP = CoM, r = w h / 2, a = 1 / (1 + r), b = r a):
    [zeta_out, xi_in] = [[a, b], [b, a]] [zeta_in, xi_out], so
    A_in = b + a^2 A_out / (1 - b A_out), B_in = a B_out / (1 - b A_out);
  stop shift (ZMP ramp to the final midpoint m, at rest at its end): xi_in = G zeta_in +
    m (1 - G) (com_plan's G).
A forward pass from zeta(t_1) then gives every boundary state and each segment's
coefficients. x and y ride together as the real and imaginary parts of complex numbers.

Height (soles above or below z = 0, or tilted). The CoM height obeys the same ODE as
x and y (com_plan: cddot_z = w^2 (c_z - p_z - h)), but the freedom used above is not
there: in a single support p_z is pinned to the support sole's surface (a ZMP off the
sole is not a contact). The double support after the current single support has it
instead. There c_xy is linear (ZMP = CoM), so the contact force is vertical whatever
c_z does, and the xy equations hold exactly for any c_z with g + cddot_z > 0; p_z is
only a label on that vertical line. Its four vertical parameters (p0, p1, alpha, beta)
are therefore all free. They must meet three conditions: zeta_z and xi_z at its start
(the current single support run from the state at t_r), and xi_z = A zeta_z + B at its
end, the chain of the later segments to rest over the final soles' mean height. A and
B are from the same sweep as x's, with the sole heights in place of the centers. Of
the one-parameter family the replan takes the least vertical acceleration (alpha,
beta) (least norm). That is (0, 0), the old plan itself, when the heights ahead have
not changed. Every other segment keeps com_plan's vertical. Without a double support
before the stop (one step ahead) a change of the heights is refused (InputError).
"""

import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.gait.com_plan import (
    _DS,
    _FS,
    _SS,
    _STOP,
    ZmpComPlan,
    _heights,
    _timeline,
    _xy,
)
from drake_walk.gait.footsteps import FootstepPlan
from drake_walk.gait.parameters import GaitParameters, natural_frequency

# A replan needs time to act on the divergent component: at least this fraction of the
# single support must remain (the denominator above vanishes as h_0 -> 0).
MIN_REMAINING_FRACTION = 0.25
# [m] How far a state may be off the chain to rest before a replan must absorb it.
HEIGHT_CONSISTENCY = 1e-9


@dataclass(frozen=True)
class Replan:
    """A replanned ZMP/CoM plan and what it cost the current support."""

    plan: ZmpComPlan  # starts at t_replan
    zmp_offset: np.ndarray  # (2,) [m], d: the ZMP's offset from the sole center, world
    support_center: np.ndarray  # (2,) [m], f: the current support sole's center


def replan_zmp_and_com(footsteps: FootstepPlan, gait: GaitParameters, t_replan: float,
                       com, com_velocity) -> Replan:
    """The exact ZMP/CoM of `footsteps` over [t_replan, end), from the CoM state.

    `footsteps` must have at least one step and t_replan must lie in its first single
    support (the first swing), with at least MIN_REMAINING_FRACTION of it ahead. com and
    com_velocity are the (x, y) [m, m/s] (or (x, y, z)) of the old plan at t_replan. See
    the module docstring for the equations.
    """
    if not isinstance(footsteps, FootstepPlan) or not footsteps.steps:
        raise InputError("footsteps: a replan needs a FootstepPlan with at least one step")
    if not footsteps.is_flat and (len(com) < 3 or len(com_velocity) < 3):
        raise InputError("com, com_velocity: a replan of footsteps at heights or tilted "
                         "needs the CoM's height and vertical velocity (x, y, z)")
    gait.validate()
    w = natural_frequency(gait.com_height)
    starts, h, codes, supports, n, mid0, mid1, feet = _timeline(footsteps)
    first = int(np.flatnonzero(codes == _SS)[0])  # the first single support
    t_start, t_end = float(starts[first]), float(starts[first] + h[first])
    t_r = float(t_replan)
    if not (math.isfinite(t_r) and t_start <= t_r
            and t_end - t_r >= MIN_REMAINING_FRACTION * (t_end - t_start)):
        raise InputError(
            f"t_replan = {t_replan!r}: must lie in the first single support [{t_start:g}, "
            f"{t_end:g}) s with at least {MIN_REMAINING_FRACTION:g} of it ahead")
    c = complex(com[0], com[1])
    v = complex(com_velocity[0], com_velocity[1])
    zeta_r, xi_r = c - v / w, c + v / w

    # The segments from t_r on: the rest of the first single support, then the plan's.
    starts = starts[first:].copy()
    h = h[first:].copy()
    codes = codes[first:].copy()
    supports = supports[first:].copy()
    starts[0], h[0] = t_r, t_end - t_r
    S = len(h)
    last = S - 1 if codes[-1] == _FS else S  # segments [0, last) move
    E = np.exp(-w * h).tolist()
    h_list = h.tolist()
    codes_list = codes.tolist()
    feet_list = feet.tolist()

    # Stop shift (as com_plan): rest at mid1 at its end.
    stop = last - 1
    assert codes_list[stop] == _STOP
    E1, h1 = E[stop], h_list[stop]
    lam1 = (1.0 - E1) / (w * h1)
    kappa1 = E1 / (lam1 - E1)
    G = -kappa1 * (1.0 - lam1)

    # Backward sweep: xi = A zeta + B at the start of each segment 1 .. stop.
    ss_of = {}  # segment index -> its single support's index among the plan's
    j = 0
    for k in range(S):
        if codes_list[k] == _SS:
            ss_of[k] = j
            j += 1
    A = _sweep_gains(w, E, h_list, codes_list, stop, G)
    centers = {k: feet_list[i] for k, i in ss_of.items()}
    B = _sweep_offsets(w, E, h_list, codes_list, stop, G, A, centers, mid1, 0j)

    p0 = np.zeros(S, dtype=complex)
    p1 = np.zeros(S, dtype=complex)
    alpha = np.zeros(S, dtype=complex)
    beta = np.zeros(S, dtype=complex)

    # The first segment: ZMP constant p = f + d, from the given state.
    f = centers[0]
    E0 = E[0]
    A1, B1 = (A[1], B[1]) if stop > 1 else (A[stop], B[stop])
    p = (A1 * E0 * E0 * zeta_r + B1 * E0 - xi_r) / (E0 - 1.0 - A1 * E0 * (1.0 - E0))
    zeta = _support_from_state(0, p, zeta_r, xi_r, E0, p0, p1, alpha, beta)
    _forward(w, E, h_list, codes_list, A, B, centers, 1, stop, last, zeta, mid1,
             kappa1, p0, p1, alpha, beta)
    values = np.stack([p0, p1, alpha, beta])
    if not np.isfinite(values).all():
        raise InputError("replan: the ZMP/CoM solution is not finite; check the durations")
    height = None if footsteps.is_flat else _replan_height(
        footsteps, w, gait.com_height, E, h_list, codes_list, A, ss_of, stop, last,
        G, kappa1, com, com_velocity)
    plan = ZmpComPlan._from_arrays(
        footsteps, w, gait.com_height, starts, h, codes, supports.astype(int),
        *(np.ascontiguousarray(_xy(np.ascontiguousarray(values[i]))) for i in range(4)),
        height)
    return Replan(plan=plan, zmp_offset=np.array([(p - f).real, (p - f).imag]),
                  support_center=np.array([f.real, f.imag]))


def _sweep_gains(w, E, h_list, codes_list, stop, G) -> list:
    """The backward sweep's A (xi = A zeta + B at the start of each segment 1 .. stop):
    the timing's alone, the same for every axis."""
    A = [0.0] * (stop + 1)
    A[stop] = G
    for k in range(stop - 1, 0, -1):
        A_out = A[k + 1]
        if codes_list[k] == _SS:
            A[k] = E[k] * E[k] * A_out
        else:  # double support, ZMP = CoM
            r = 0.5 * w * h_list[k]
            a = 1.0 / (1.0 + r)
            b = r * a
            A[k] = b + a * a * A_out / (1.0 - b * A_out)
    return A


def _sweep_offsets(w, E, h_list, codes_list, stop, G, A, centers, mid1, zero) -> list:
    """The backward sweep's B for one axis (complex x + i y, or the height): centers
    maps each single support's segment index to its ZMP, mid1 is the final one."""
    B = [zero] * (stop + 1)
    B[stop] = mid1 * (1.0 - G)
    for k in range(stop - 1, 0, -1):
        A_out, B_out = A[k + 1], B[k + 1]
        if codes_list[k] == _SS:
            e, f = E[k], centers[k]
            q = f * (1.0 - e)
            B[k] = e * (A_out * q + B_out) + q
        else:
            r = 0.5 * w * h_list[k]
            a = 1.0 / (1.0 + r)
            B[k] = a * B_out / (1.0 - r * a * A_out)
    return B


def _support_from_state(k, p, zeta, xi, e, p0, p1, alpha, beta):
    """Segment k with its ZMP held at p from the state (zeta, xi) at its start; returns
    zeta at its end."""
    p0[k] = p1[k] = p
    alpha[k] = 0.5 * (zeta - p)
    beta[k] = 0.5 * (xi - p) / e
    return p + (zeta - p) * e


def _forward(w, E, h_list, codes_list, A, B, centers, first, stop, last, zeta, mid1,
             kappa1, p0, p1, alpha, beta) -> None:
    """The forward pass from zeta at the start of segment `first` over the segments
    first .. stop - 1, then the stop shift (rest at mid1) and the final stand."""
    for k in range(first, stop):
        xi_in = A[k] * zeta + B[k]
        if codes_list[k] == _SS:
            e, fk = E[k], centers[k]
            zeta_out = e * zeta + fk * (1.0 - e)
            xi_out = A[k + 1] * zeta_out + B[k + 1]
            p0[k] = p1[k] = fk
            alpha[k] = 0.5 * (zeta - fk)
            beta[k] = 0.5 * (xi_out - fk)
        else:
            r = 0.5 * w * h_list[k]
            a = 1.0 / (1.0 + r)
            b = r * a
            xi_out = (A[k + 1] * a * zeta + B[k + 1]) / (1.0 - A[k + 1] * b)
            zeta_out = a * zeta + b * xi_out
            p0[k] = 0.5 * (zeta + xi_in)
            p1[k] = 0.5 * (zeta_out + xi_out)
        zeta = zeta_out
    h1 = h_list[stop]
    start = mid1 - kappa1 * (zeta - mid1)
    m_w = (mid1 - start) / (w * h1)
    p0[stop], p1[stop] = start, mid1
    alpha[stop], beta[stop] = 0.5 * (zeta - start + m_w), -0.5 * m_w
    if last < len(p0):
        p0[-1] = p1[-1] = mid1


def _replan_height(footsteps, w, com_height, E, h_list, codes_list, A, ss_of, stop,
                   last, G, kappa1, com, com_velocity) -> tuple:
    """The vertical of a replan (module docstring, "Height"): (p0, p1, alpha, beta) of
    p_z and c_z - h per segment, from the CoM's height and vertical velocity at t_r."""
    _, z_mid1, z_feet = _heights(footsteps)
    mid1 = z_mid1.real
    centers = {k: float(z_feet[i].real) for k, i in ss_of.items()}
    S = len(h_list)
    p0, p1, alpha, beta = (np.zeros(S) for _ in range(4))
    y, v = float(com[2]) - com_height, float(com_velocity[2])
    E0 = E[0]
    zeta = _support_from_state(0, centers[0], y - v / w, y + v / w, E0, p0, p1, alpha,
                               beta)
    xi = centers[0] + 2.0 * beta[0]  # at the end of the first single support
    B = _sweep_offsets(w, E, h_list, codes_list, stop, G, A, centers, mid1, 0.0)
    if stop == 1:  # the stop shift follows: it has no freedom left for the height
        if abs(xi - (A[1] * zeta + B[1])) > HEIGHT_CONSISTENCY:
            raise InputError(
                "footsteps: the CoM height cannot follow new heights ahead of a last "
                "single support (no double support to absorb them); plan two steps or "
                "more ahead")
        _forward(w, E, h_list, codes_list, A, B, centers, 1, stop, last, zeta, mid1,
                 kappa1, p0, p1, alpha, beta)
        return p0, p1, alpha, beta
    # The double support after it, all four free: it starts from the state (zeta, xi)
    # and ends on the chain xi = A2 zeta + B2; of the solutions the least vertical
    # acceleration (alpha, beta), which is the old plan's (0, 0) if nothing changed.
    e1, h1 = E[1], h_list[1]
    A2, B2 = A[2], B[2]
    s0 = 0.5 * w * (xi - zeta)
    constant = (1.0 - A2) * (zeta + s0 / w + s0 * h1) + (1.0 + A2) * s0 / w - B2
    c_alpha = (1.0 - A2) * (w * h1 - 1.0) + (1.0 + A2) - 2.0 * A2 * e1
    c_beta = 2.0 - (1.0 - A2) * e1 * (1.0 + w * h1) - (1.0 + A2) * e1
    norm = c_alpha * c_alpha + c_beta * c_beta
    a1, b1 = -constant * c_alpha / norm, -constant * c_beta / norm
    slope = s0 + w * (a1 - e1 * b1)
    p0[1] = zeta + s0 / w - a1 - e1 * b1
    p1[1] = p0[1] + slope * h1
    alpha[1], beta[1] = a1, b1
    zeta = p1[1] - slope / w + 2.0 * a1 * e1
    _forward(w, E, h_list, codes_list, A, B, centers, 2, stop, last, zeta, mid1,
             kappa1, p0, p1, alpha, beta)
    return p0, p1, alpha, beta


def continuity_jump(old: ZmpComPlan, new: ZmpComPlan, t: float) -> float:
    """The largest difference of CoM position [m] and velocity [m/s] between two plans
    at time t (what a replan at t must keep at round-off)."""
    a, b = old.sample(t), new.sample(t)
    return float(max(np.abs(a.com - b.com).max(), np.abs(a.com_velocity
                                                          - b.com_velocity).max()))


def zmp_in_sole(offset, sole_yaw: float, half_length: float, half_width: float) -> bool:
    """Whether a ZMP offset (x, y) [m] from a sole's center, in world, is inside the
    sole rectangle (half extents [m], axes turned by sole_yaw [rad])."""
    c, s = math.cos(sole_yaw), math.sin(sole_yaw)
    forward = c * offset[0] + s * offset[1]
    lateral = -s * offset[0] + c * offset[1]
    return abs(forward) <= half_length and abs(lateral) <= half_width
