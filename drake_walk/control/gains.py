"""The walking controller's law (paper Sec. V, Eq. 31) and the algebra of its stability.

Per axis i = x, y the control input is (Eq. 31, with the NOTES.md erratum: the
feed-forward term is the desired CoM *velocity*)

    u_i = cdot_i^d - k_p,i e_p,i + k_c,i e_c,i,   e_p = p^d - p,  e_c = c^d - c.

With the simplified plant (Eq. 30, cdot = u + eps, p = c - cddot / omega_n^2) the errors
obey (Eq. 35-36)

    edot_c = -k_c e_c + k_p e_p - eps
    edot_p = (omega_n^2 - k_c^2)/k_p e_c + (k_p k_c - omega_n^2)/k_p e_p
             + (epsdot - k_c eps)/k_p,

a linear system x' = A x + B (eps, epsdot) with trace(A) = -omega_n^2/k_p and
det(A) = omega_n^2 (k_c - k_p)/k_p, so it is exactly (Hurwitz) stable iff 0 < k_p < k_c,
and then input-to-state stable (every Hurwitz linear system is ISS).

The paper's conditions, resolved (see `theorem_conditions_hold`,
`lyapunov_conditions_hold`, `remark1_conditions_hold`):

* Eq. (32) as printed: exists 0 < beta < omega_n, 0 < gamma^2 < (omega_n^2 - beta^2)/
  omega_n with k_c > omega_n and 0 < k_p < (omega_n^2 - beta^2)/omega_n - gamma^2. The
  right side increases to omega_n as beta, gamma -> 0 (never reached), so (32) is
  exactly  k_c > omega_n  and  0 < k_p < omega_n  -- identical to Remark 1.
* What the proof needs: V-dot of Eq. (38) is negative off the disturbance iff its e_p^2
  coefficient k_p [omega_n^2 - (k_p + gamma^2) k_c - beta^2] > 0 for some beta, gamma > 0,
  i.e. (supremum beta, gamma -> 0)  k_p k_c < omega_n^2,  with k_c > omega_n (V of Eq. 37
  positive definite; the e_c^2 term then holds with any alpha^2 < k_c). Eq. (32) replaced
  k_c by omega_n in that coefficient, so for k_c > omega_n it overstates the k_p range:
  the proof covers only 0 < k_p < omega_n^2 / k_c. The paper's x gains (k_p, k_c) =
  (3.0, 6.6) with omega_n = 3.78 satisfy (32) but not the proof (3.0 * 6.6 = 19.8 >
  14.28); they are nevertheless exactly stable (3.0 < 6.6).
"""

import math

import numpy as np

from drake_walk.common.errors import InputError

AXES = ("x", "y")


class GainConditionWarning(UserWarning):
    """Gains that are exactly stable but outside the paper's stated conditions (32)/R1."""


def control_input(com_desired, com_velocity_desired, zmp_desired, com_measured,
                  zmp_measured, k_p, k_c):
    """u = cdot^d - k_p (p^d - p) + k_c (c^d - c) per axis (Eq. 31) [m/s].

    All arguments are per-axis arrays of the same length (2 for x, y) in SI units;
    k_p, k_c [1/s] may be scalars or per-axis arrays.
    """
    return control_law(*(np.asarray(value, dtype=float) for value in (
        com_desired, com_velocity_desired, zmp_desired, com_measured, zmp_measured, k_p,
        k_c)))


def control_law(com_desired, com_velocity_desired, zmp_desired, com_measured,
                zmp_measured, k_p, k_c):
    """Eq. (31) as `control_input`, on Python floats (one axis) or arrays alike, without
    converting them: the walking controller's per-tick form."""
    return (com_velocity_desired - k_p * (zmp_desired - zmp_measured)
            + k_c * (com_desired - com_measured))


def _require_finite(name, value):
    if not (isinstance(value, (int, float, np.floating, np.integer))
            and not isinstance(value, bool) and math.isfinite(value)):
        raise InputError(f"{name} = {value!r}: must be a finite number")
    return float(value)


def require_omega(omega_n):
    omega_n = _require_finite("omega_n", omega_n)
    if not omega_n > 0:
        raise InputError(f"omega_n = {omega_n!r}: must be > 0 rad/s")
    return omega_n


def error_dynamics_matrix(k_p, k_c, omega_n):
    """A of the error dynamics d/dt (e_c, e_p) = A (e_c, e_p) for eps = 0 (Eq. 35-36).

    Raises InputError for k_p = 0, where the (e_c, e_p) model is undefined (Eq. 36 divides
    by k_p: without ZMP feedback e_p is not a state but e_c - edot_c'/omega_n^2).
    """
    k_p = _require_finite("k_p", k_p)
    k_c = _require_finite("k_c", k_c)
    w2 = require_omega(omega_n) ** 2
    if k_p == 0:
        raise InputError("k_p = 0: the (e_c, e_p) error model (Eq. 36) needs k_p != 0")
    return np.array([[-k_c, k_p],
                     [(w2 - k_c ** 2) / k_p, (k_p * k_c - w2) / k_p]])


def error_dynamics_eigenvalues(k_p, k_c, omega_n):
    """Eigenvalues [1/s] of `error_dynamics_matrix`, roots of
    s^2 + (omega_n^2/k_p) s + omega_n^2 (k_c - k_p)/k_p, sorted by real part."""
    ev = np.linalg.eigvals(error_dynamics_matrix(k_p, k_c, omega_n))
    return ev[np.lexsort((ev.imag, ev.real))]


def exactly_stable(k_p, k_c, omega_n):
    """True iff the error dynamics are Hurwitz: k_p != 0 and both eigenvalues have
    negative real part; in closed form 0 < k_p < k_c (trace -omega_n^2/k_p < 0, det
    omega_n^2 (k_c - k_p)/k_p > 0)."""
    if _require_finite("k_p", k_p) == 0:
        _require_finite("k_c", k_c)
        require_omega(omega_n)
        return False
    return bool(np.all(error_dynamics_eigenvalues(k_p, k_c, omega_n).real < 0))


def eq32_kp_bound(omega_n, beta, gamma):
    """The right side of Eq. (32): (omega_n^2 - beta^2)/omega_n - gamma^2 [1/s]."""
    return (omega_n ** 2 - beta ** 2) / omega_n - gamma ** 2


def theorem_conditions_hold(k_p, k_c, omega_n):
    """Eq. (32) as printed, with its arbitrary beta, gamma resolved in closed form.

    Exists beta in (0, omega_n), gamma in (0, sqrt((omega_n^2 - beta^2)/omega_n)) with
    k_c > omega_n and 0 < k_p < (omega_n^2 - beta^2)/omega_n - gamma^2. The bound's
    supremum over beta, gamma is omega_n (not attained), so this is k_c > omega_n and
    0 < k_p < omega_n: the same region as Remark 1. It is NOT what the proof of Eq. (38)
    establishes; see `lyapunov_conditions_hold`.
    """
    k_p = _require_finite("k_p", k_p)
    k_c = _require_finite("k_c", k_c)
    w = require_omega(omega_n)
    return bool(k_c > w and 0 < k_p < w)


def lyapunov_conditions_hold(k_p, k_c, omega_n):
    """What Eq. (37)-(38) really need for V-dot < 0 off the disturbance.

    V (37) is positive definite iff k_c > omega_n (and k_p != 0); the e_p^2 coefficient of
    (38), k_p [omega_n^2 - (k_p + gamma^2) k_c - beta^2], is positive for some beta, gamma
    > 0 iff 0 < k_p and k_p k_c < omega_n^2. So: k_c > omega_n and 0 < k_p < omega_n^2/k_c.
    """
    k_p = _require_finite("k_p", k_p)
    k_c = _require_finite("k_c", k_c)
    w = require_omega(omega_n)
    return bool(k_c > w and 0 < k_p and k_p * k_c < w * w)


def remark1_conditions_hold(k_p, k_c, omega_n):
    """Remark 1 (and NOTES.md): k_c > omega_n and 0 < k_p < omega_n."""
    k_p = _require_finite("k_p", k_p)
    k_c = _require_finite("k_c", k_c)
    w = require_omega(omega_n)
    return bool(k_c > w and 0 < k_p < w)


def lyapunov_function(e_c, e_p, k_p, k_c, omega_n):
    """V = 1/2 [(k_c^2 - omega_n^2) e_c^2 + k_p^2 e_p^2] of Eq. (37) [m^2/s^2]."""
    e_c = np.asarray(e_c, dtype=float)
    e_p = np.asarray(e_p, dtype=float)
    return 0.5 * ((k_c ** 2 - omega_n ** 2) * e_c ** 2 + k_p ** 2 * e_p ** 2)


def check_gains(k_p, k_c, omega_n, axis="x"):
    """Warnings (list of one-line strings) for one axis's gains; raises for unstable ones.

    Raises InputError when the error dynamics (Eq. 35-36) are not exactly stable, i.e.
    unless 0 < k_p < k_c. Returns a warning when the gains are stable but outside Eq. (32)
    / Remark 1 (k_c > omega_n, 0 < k_p < omega_n). The stricter condition the Lyapunov
    proof needs (k_p k_c < omega_n^2, `lyapunov_conditions_hold`) is not warned about:
    exact stability already guarantees ISS for every gain pair this accepts.
    """
    k_p = _require_finite(f"k_p[{axis}]", k_p)
    k_c = _require_finite(f"k_c[{axis}]", k_c)
    w = require_omega(omega_n)
    if not exactly_stable(k_p, k_c, w):
        raise InputError(
            f"gains on axis {axis} (k_p, k_c) = ({k_p:g}, {k_c:g}): the error dynamics "
            f"are unstable; valid gains satisfy 0 < k_p < k_c (Remark 1: k_c > "
            f"{w:.4g} and 0 < k_p < {w:.4g})")
    out = []
    if not (theorem_conditions_hold(k_p, k_c, w) and remark1_conditions_hold(k_p, k_c, w)):
        out.append(
            f"gains on axis {axis} (k_p, k_c) = ({k_p:g}, {k_c:g}) are stable but outside "
            f"Eq. (32) / Remark 1 (k_c > {w:.4g} and 0 < k_p < {w:.4g}) rad/s")
    return out


def per_axis(name, value):
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size == 1:
        arr = np.repeat(arr, 2)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise InputError(f"{name} = {value!r}: must be 2 finite numbers (x, y) or one")
    return arr
