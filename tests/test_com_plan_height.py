"""Pure math: the exact ZMP/CoM plan of footsteps at different heights (stairs, ramps)."""

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from drake_walk.common.errors import InputError
from drake_walk.gait.com_plan import plan_zmp_and_com
from drake_walk.gait.footsteps import (
    Footstep,
    FootstepPlan,
    PhaseKind,
    Side,
    footstep_array,
    footstep_plan_from_list,
    place_on_terrain,
    straight_walk,
    surface_tilt,
    turning_walk,
)
from drake_walk.gait.parameters import GRAVITY, GaitParameters

GAIT = GaitParameters()
A = GAIT.half_step_width
RISE, RUN = 0.12, 0.25  # [m], the stairs' step
STAIRS_START = 0.4  # [m], x of the first riser
STEPS = 4  # risers up, then as many down
LANDING = 0.5  # [m], length of the top landing beyond the last tread up
RAMP_SLOPE = 0.1  # rise over run


def stairs_height(x, y=0.0):
    """Up STEPS steps, a top landing, down STEPS steps (height [m] at x)."""
    x = np.asarray(x, dtype=float)
    up = np.clip(np.floor((x - STAIRS_START) / RUN) + 1, 0, STEPS)
    top_end = STAIRS_START + (STEPS - 1) * RUN + LANDING
    down = np.clip(np.floor((x - top_end) / RUN) + 1, 0, STEPS)
    return RISE * (up - down)


def stairs_plan(flat_steps: int = 1) -> FootstepPlan:
    """Step-to stairs: both feet on every tread, up, across the landing and down."""
    top_end = STAIRS_START + (STEPS - 1) * RUN + LANDING
    centers = [0.15 * (k + 1) for k in range(flat_steps)]
    centers += [STAIRS_START + RUN * (k + 0.5) for k in range(STEPS)]
    centers += [top_end - 0.25]
    centers += [top_end + RUN * (k + 0.5) for k in range(STEPS - 1)]
    centers += [top_end + (STEPS - 1) * RUN + 0.3]
    rows = [(side, x, A if side == 0 else -A, 0.0, float(stairs_height(x)))
            for x in centers for side in (0, 1)]
    return footstep_plan_from_list(GAIT, rows)


def ramp_height(x, y=0.0):
    return RAMP_SLOPE * np.asarray(x, dtype=float)


def ramp_normal(x, y=0.0):
    return np.array([-RAMP_SLOPE, 0.0, 1.0])


PLANS = {
    "stairs": lambda: stairs_plan(1),
    "stairs_from_the_first_step": lambda: stairs_plan(0),
    "ramp": lambda: place_on_terrain(straight_walk(GAIT, 8), ramp_height, ramp_normal),
    # Flat ground, then a ramp up from x = 0.25: the heights have a kink.
    "onto_a_ramp": lambda: place_on_terrain(
        turning_walk(GAIT, 8, 0.1), lambda x, y: RAMP_SLOPE * max(x - 0.25, 0.0)),
}


def _dense(zc, n=40001):
    return np.linspace(0.0, zc.duration, n)


@pytest.mark.parametrize("name", PLANS)
def test_3d_zmp_equation_holds_exactly(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    t = _dense(zc)
    c, cdd = zc.com(t), zc.com_acceleration(t)
    p = zc.zmp_3d(t)
    # The point-mass ZMP at height p_z (no angular momentum about the CoM).
    realised = c[:, :2] - (c[:, 2:] - p[:, 2:]) * cdd[:, :2] / (GRAVITY + cdd[:, 2:])
    assert np.abs(p[:, :2] - realised).max() < 1e-9
    # ... because c_z obeys the horizontal axes' ODE with the reference p_z + h.
    h = GAIT.com_height
    assert np.abs(cdd[:, 2] - zc.omega ** 2 * (c[:, 2] - p[:, 2] - h)).max() < 1e-9
    # The feet push: the vertical contact force stays well above zero.
    assert zc.min_vertical_force_ratio(t) > 0.5


@pytest.mark.parametrize("name", PLANS)
def test_height_starts_and_stops_at_rest_over_the_soles(name):
    plan = PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    shifts = {p.kind: p for p in plan.phases}
    ends = np.array([0.0, shifts[PhaseKind.START_SHIFT].t_start,
                     shifts[PhaseKind.STOP_SHIFT].t_end, zc.duration])
    assert_allclose(zc.com_velocity(ends), 0.0, atol=1e-9)
    assert_allclose(zc.com_acceleration(ends), 0.0, atol=1e-9)
    h = GAIT.com_height
    assert_allclose(zc.com(ends)[:, 2], [h + plan.initial_midpoint_height()] * 2
                    + [h + plan.final_midpoint_height()] * 2, atol=1e-9)
    assert_allclose(zc.zmp_height(ends[[0, -1]]),
                    [plan.initial_midpoint_height(), plan.final_midpoint_height()],
                    atol=1e-12)


@pytest.mark.parametrize("name", PLANS)
def test_height_is_continuous_with_continuous_velocity(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    tb = zc.boundary_times
    # A 1e-12 s step moves c_z by |cdot_z| 1e-12 and cdot_z by |cddot_z| 1e-12.
    assert np.abs(zc.com(tb - 1e-12) - zc.com(tb)).max() < 1e-9
    assert np.abs(zc.com_velocity(tb - 1e-12) - zc.com_velocity(tb)).max() < 1e-9


@pytest.mark.parametrize("name", PLANS)
def test_height_derivatives_match_finite_differences(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    t = np.linspace(0.01, zc.duration - 0.01, 3001)
    t = t[np.abs(t[:, None] - zc.boundary_times[None, :]).min(axis=1) > 2e-6]
    dt = 1e-6
    v = (zc.com(t + dt) - zc.com(t - dt)) / (2 * dt)
    a = (zc.com_velocity(t + dt) - zc.com_velocity(t - dt)) / (2 * dt)
    # Central differences: truncation ~dt^2 |c'''| and round-off ~1e-16 / dt.
    assert_allclose(zc.com_velocity(t), v, atol=1e-7)
    assert_allclose(zc.com_acceleration(t), a, atol=1e-7)


@pytest.mark.parametrize("name", PLANS)
def test_zmp_height_is_the_support_soles_in_single_support(name):
    plan = PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    for phase in plan.phases:
        if phase.kind != PhaseKind.SINGLE_SUPPORT:
            continue
        t = np.linspace(phase.t_start, phase.t_end, 7)[:-1]
        support = Side.RIGHT if phase.support == 2 else Side.LEFT
        z = plan.foot_surfaces(t[0])[support][0]
        assert_allclose(zc.zmp_height(t), z, rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", PLANS)
def test_sweep_equals_the_dense_solve(name):
    plan = PLANS[name]()
    sweep, dense = plan_zmp_and_com(plan, GAIT), plan_zmp_and_com(plan, GAIT, "dense")
    assert_allclose(sweep.height_parameters(), dense.height_parameters(), rtol=0,
                    atol=1e-12)
    t = _dense(sweep, 2001)
    assert_allclose(sweep.com(t), dense.com(t), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", PLANS)
def test_heights_do_not_change_the_horizontal_plan(name):
    """x and y obey today's equations whatever the heights: the same numbers."""
    plan = PLANS[name]()
    flat = FootstepPlan(plan.initial_left, plan.initial_right, tuple(
        Footstep(s.side, s.x, s.y, s.yaw) for s in plan.steps))
    assert flat.is_flat and not plan.is_flat
    for method in ("sweep", "dense"):
        a, b = plan_zmp_and_com(plan, GAIT, method), plan_zmp_and_com(flat, GAIT, method)
        assert_array_equal(a.parameters(), b.parameters())
        t = _dense(a, 501)
        assert_array_equal(a.zmp(t), b.zmp(t))
        assert_array_equal(a.com(t)[:, :2], b.com(t)[:, :2])


def test_ramp_is_kajitas_3d_linear_inverted_pendulum():
    """All ZMPs on one plane z = k x: the CoM moves on the parallel plane h above it."""
    zc = plan_zmp_and_com(PLANS["ramp"](), GAIT)
    t = _dense(zc, 4001)
    c, p = zc.com(t), zc.zmp_3d(t)
    assert_allclose(p[:, 2], RAMP_SLOPE * p[:, 0], rtol=0, atol=1e-12)
    assert_allclose(c[:, 2], GAIT.com_height + RAMP_SLOPE * c[:, 0], rtol=0, atol=1e-12)


def test_stairs_climb_the_whole_rise_and_come_back():
    plan = stairs_plan(1)
    zc = plan_zmp_and_com(plan, GAIT)
    t = _dense(zc)
    cz = zc.com(t)[:, 2]
    h = GAIT.com_height
    assert cz[0] == h and cz[-1] == pytest.approx(h, abs=1e-12)
    assert cz.max() == pytest.approx(h + STEPS * RISE, abs=2e-3)
    # Never more than half a step's rise from h above the support sole height.
    assert np.abs(cz - zc.zmp_height(t) - h).max() < RISE / 2


def test_flat_plan_is_the_plan_before_heights():
    """Recorded from the commit before heights existed (paper's default walk, 10
    steps). The sweep's parameters equal bit for bit and its values at the sample
    times to an ulp or two (numpy's vectorised exp differs by that between releases:
    numpy 2.4.6 puts one CoM value of 603 7e-18 m off); the dense method goes through
    LAPACK, whose builds differ in the last digits (2e-13 relative here)."""
    reference = np.load(Path(__file__).parent / "data" / "flat_plan_before_heights.npz")
    plan = straight_walk(GAIT, 10)
    t = reference["t"]
    tolerance = {"sweep": dict(rtol=4e-16, atol=1e-17), "dense": dict(rtol=1e-12,
                                                                      atol=1e-15)}
    for method in ("sweep", "dense"):
        zc = plan_zmp_and_com(plan, GAIT, method)
        assert zc.flat
        if method == "sweep":
            assert_array_equal(zc.parameters(), reference[f"{method}_parameters"])
        else:
            assert_allclose(zc.parameters(), reference[f"{method}_parameters"],
                            **tolerance[method])
        for field in ("zmp", "com", "com_velocity", "com_acceleration"):
            assert_allclose(getattr(zc, field)(t), reference[f"{method}_{field}"],
                            err_msg=f"{method} {field}", **tolerance[method])
        samples = np.array(
            [np.r_[s.zmp, s.com, s.com_velocity, s.com_acceleration, s.support_phase]
             for s in (zc.sample(float(x)) for x in t)])
        assert_allclose(samples, reference[f"{method}_sample"], **tolerance[method])
        assert_array_equal(zc.zmp_height(t), 0.0)


def test_flat_ground_through_the_height_api_is_the_flat_plan():
    plan = straight_walk(GAIT, 6)
    placed = place_on_terrain(plan, lambda x, y: 0.0)
    assert placed == plan and placed.is_flat
    a, b = plan_zmp_and_com(plan, GAIT), plan_zmp_and_com(placed, GAIT)
    t = _dense(a, 501)
    assert_array_equal(a.com(t), b.com(t))
    assert_array_equal(a.com(t)[:, 2], GAIT.com_height)


def test_level_soles_at_one_height_keep_the_com_that_high_above_them():
    plan = place_on_terrain(straight_walk(GAIT, 4), lambda x, y: 0.3)
    zc = plan_zmp_and_com(plan, GAIT)
    t = _dense(zc, 1001)
    assert_allclose(zc.com(t)[:, 2], 0.3 + GAIT.com_height, rtol=0, atol=1e-12)
    assert_allclose(zc.com_velocity(t)[:, 2], 0.0, atol=1e-12)
    assert_allclose(zc.zmp_height(t), 0.3, rtol=0, atol=1e-12)


def test_scalar_sample_carries_the_height():
    zc = plan_zmp_and_com(stairs_plan(1), GAIT)
    for t in np.linspace(-0.3, zc.duration + 0.3, 377).tolist():
        s = zc.sample(t)
        T = np.array([t])
        assert_allclose(s.com, zc.com(T)[0], rtol=0, atol=1e-13)
        assert_allclose(s.com_velocity, zc.com_velocity(T)[0], rtol=0, atol=1e-13)
        assert_allclose(s.com_acceleration, zc.com_acceleration(T)[0], rtol=0, atol=1e-12)
        assert s.zmp_height == pytest.approx(zc.zmp_height(T)[0], abs=1e-13)
        for method in ("com", "com_velocity", "com_acceleration"):
            assert_allclose(getattr(zc, method)(t), getattr(zc, method)(T), rtol=0,
                            atol=1e-12)
    segment = zc.segments[3]
    assert segment.zmp_height_start == pytest.approx(zc.zmp_height(
        np.array([segment.t_start]))[0], abs=1e-15)


def test_footsteps_carry_their_surface():
    plan = stairs_plan(1)
    rows = footstep_array(plan, surfaces=True)
    assert rows.shape == (2 + len(plan.steps), 7)
    assert_array_equal(footstep_array(plan), rows[:, :4])
    assert_allclose(rows[2:, 4], [s.z for s in plan.steps])
    assert plan.final_left_surface[0] == pytest.approx(0.0)
    ramp = PLANS["ramp"]()
    assert all(s.pitch == pytest.approx(-math.atan(RAMP_SLOPE)) for s in ramp.steps)
    assert ramp.steps[2].z == pytest.approx(RAMP_SLOPE * ramp.steps[2].x)
    # A yawed sole on the same ramp rolls instead of pitching.
    roll, pitch = surface_tilt(ramp_normal(0.0), math.pi / 2)
    assert roll == pytest.approx(-math.atan(RAMP_SLOPE)) and pitch == pytest.approx(0.0)
    with pytest.raises(InputError, match="roll and pitch"):
        footstep_plan_from_list(GAIT, [(0, 0.1, A, 0.0, 0.0, 1.0, 0.0)])
    with pytest.raises(InputError, match=r"rows\[0\] surface"):
        footstep_plan_from_list(GAIT, [(0, 0.1, A, 0.0, math.nan)])
    with pytest.raises(InputError, match="initial_left_surface"):
        FootstepPlan((0, A, 0), (0, -A, 0), initial_left_surface=(0.0, 0.0))
    with pytest.raises(InputError, match="normal"):
        surface_tilt((0.0, 0.0, -1.0), 0.0)
    placed = footstep_plan_from_list(GAIT, [(0, 0.1, A, 0.0)],
                                     initial_left=(0.0, A, 0.0, 0.2))
    assert placed.initial_left_surface == (0.2, 0.0, 0.0)


def test_zmp_compensation_keeps_the_height_plan():
    """A horizontal ZMP offset leaves c_z as it was, on the refined grid too."""
    from drake_walk.gait.zmp_compensation import plan_with_zmp_offset

    base = plan_zmp_and_com(stairs_plan(1), GAIT)
    t_offset = np.linspace(0.0, base.duration, 97)
    offset = 0.004 * np.column_stack([np.sin(t_offset), np.cos(3 * t_offset)])
    compensated = plan_with_zmp_offset(base, t_offset, offset)
    t = _dense(base, 4001)
    for field in ("com", "com_velocity", "com_acceleration"):
        assert_allclose(getattr(compensated, field)(t)[:, 2], getattr(base, field)(t)[:, 2],
                        rtol=0, atol=1e-11, err_msg=field)
    assert_allclose(compensated.zmp_height(t), base.zmp_height(t), rtol=0, atol=1e-12)
    # Its own ZMP equation still holds with the sphere ZMP.
    c, cdd = compensated.com(t), compensated.com_acceleration(t)
    p = compensated.sphere_zmp(t)
    pz = compensated.zmp_height(t)[:, None]
    realised = c[:, :2] - (c[:, 2:] - pz) * cdd[:, :2] / (GRAVITY + cdd[:, 2:])
    assert np.abs(p - realised).max() < 1e-9
