"""Pure math: the paper's periodic ZMP/CoM solution (Eq. 4-13)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GRAVITY, GaitParameters, natural_frequency
from drake_walk.gait.periodic import (
    lateral_offset,
    periodic_footsteps,
    periodic_reference,
    sagittal_offset,
)


def test_natural_frequency_paper_value():
    # NOTES.md: omega_n = sqrt(9.81 / 0.687) = 3.78 rad/s.
    assert natural_frequency(0.687) == pytest.approx(math.sqrt(GRAVITY / 0.687))
    assert natural_frequency(0.687) == pytest.approx(3.78, abs=5e-3)


@pytest.mark.parametrize("height, gravity", [(0.0, 9.81), (-1.0, 9.81), (math.nan, 9.81),
                                             (0.7, 0.0), (0.7, math.inf)])
def test_natural_frequency_rejects_bad_input(height, gravity):
    with pytest.raises(InputError, match="must be"):
        natural_frequency(height, gravity)


def test_offsets_paper_values():
    # NOTES.md: Eq. (8) gives K_x = 0.029405 m and Eq. (13) K_y = 0.022977 m.
    gait = GaitParameters()
    assert sagittal_offset(gait) == pytest.approx(0.029405, abs=1e-6)
    assert lateral_offset(gait) == pytest.approx(0.022977, abs=1e-6)


def test_offsets_validate_the_gait():
    with pytest.raises(InputError, match="double_support_change_time"):
        sagittal_offset(GaitParameters(double_support_change_time=0.6))


def _dense_times(periods, gait, n=20001):
    t = np.linspace(0.0, periods * gait.step_period, n)[:-1]
    return t


def test_periodic_reference_satisfies_zmp_equation_and_boundary_conditions():
    gait = GaitParameters()
    w = natural_frequency(gait.com_height)
    sample = periodic_reference(gait, _dense_times(4, gait))
    # Eq. (1)-(2) hold everywhere, including double support (ZMP = CoM, cddot = 0).
    assert_allclose(sample.zmp, sample.com - sample.com_acceleration / w**2, atol=1e-12)
    Kx, Ky = sagittal_offset(gait), lateral_offset(gait)
    t_d, T = gait.double_support_change_time, gait.step_period
    at = periodic_reference(gait, np.array([0.0, t_d, T - t_d, T, T + t_d]))
    assert_allclose(at.com[:, 0], [0, Kx, 2 * gait.half_step_length - Kx,
                                   2 * gait.half_step_length, 2 * gait.half_step_length + Kx],
                    atol=1e-12)
    assert_allclose(at.com[:, 1], [0, Ky, Ky, 0, -Ky], atol=1e-12)
    assert_allclose(at.com_velocity[:, 0], Kx / t_d, atol=1e-12)  # Eq. (8): cdot(t_d)=cdot(T-t_d)
    assert_allclose(at.com_velocity[:, 1], [Ky / t_d, Ky / t_d, -Ky / t_d, -Ky / t_d,
                                            -Ky / t_d], atol=1e-12)


def test_periodic_reference_is_continuous_in_position_and_velocity():
    gait = GaitParameters()
    T, t_d = gait.step_period, gait.double_support_change_time
    knots = np.array([k * T + o for k in range(1, 4) for o in (0.0, t_d, T - t_d)])
    before, after = periodic_reference(gait, knots - 1e-12), periodic_reference(gait, knots)
    assert_allclose(before.com, after.com, atol=1e-9)
    assert_allclose(before.com_velocity, after.com_velocity, atol=1e-9)


def test_periodic_reference_numerical_derivatives():
    gait = GaitParameters()
    t = np.linspace(0.05, 3.95, 397)
    h = 1e-6
    lo, mid, hi = (periodic_reference(gait, t + d) for d in (-h, 0.0, h))
    assert_allclose((hi.com - lo.com) / (2 * h), mid.com_velocity, atol=1e-6)
    # Away from the acceleration jumps at t_d and T - t_d.
    tau = np.mod(t, gait.step_period)
    keep = (np.abs(tau - 0.1) > 1e-3) & (np.abs(tau - 0.9) > 1e-3)
    assert_allclose(((hi.com_velocity - lo.com_velocity) / (2 * h))[keep],
                    mid.com_acceleration[keep], atol=1e-4)


def test_periodic_reference_zmp_shape():
    gait = GaitParameters()
    T, t_d, B, A = (gait.step_period, gait.double_support_change_time,
                    gait.half_step_length, gait.half_step_width)
    sample = periodic_reference(gait, np.array([0.5, 1.5, 2.5, 0.05]))
    assert_allclose(sample.zmp[:3], [[B, A], [3 * B, -A], [5 * B, A]], atol=1e-15)
    assert_allclose(sample.zmp[3], sample.com[3])  # double support: ZMP = CoM


def test_periodic_reference_rejects_negative_time():
    with pytest.raises(InputError, match="t"):
        periodic_reference(GaitParameters(), np.array([-0.1, 0.0]))


def test_periodic_footsteps():
    gait = GaitParameters()
    rows = periodic_footsteps(gait, 3)
    assert_allclose(rows, [[0, 0.1, 0.09, 0], [1, 0.3, -0.09, 0], [0, 0.5, 0.09, 0]])
    assert periodic_footsteps(gait, 0).shape == (0, 4)
    with pytest.raises(InputError, match="periods"):
        periodic_footsteps(gait, -1)
