"""Pure math: the exact ZMP/CoM of footstep plans (closed form per segment)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait.com_plan import plan_zmp_and_com
from drake_walk.gait.footsteps import (
    PhaseKind,
    Side,
    footstep_plan_from_list,
    sideways_walk,
    straight_walk,
    turning_walk,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.gait.periodic import periodic_reference

GAIT = GaitParameters()
SOLE_LENGTH, SOLE_WIDTH = 0.22, 0.12  # [m], the sole rectangle

PLANS = {
    "stand": lambda: straight_walk(GAIT, 0),
    "one_step": lambda: straight_walk(GAIT, 1),
    "two_steps": lambda: straight_walk(GAIT, 2),
    "straight_20": lambda: straight_walk(GAIT, 20),
    "right_first": lambda: straight_walk(GAIT, 5, first_swing=Side.RIGHT),
    "turning": lambda: turning_walk(GAIT, 10, 0.2),
    "turning_right": lambda: turning_walk(GAIT, 9, -0.3, first_swing=Side.RIGHT),
    "sideways": lambda: sideways_walk(GAIT, 8, 0.06),
    "from_list": lambda: footstep_plan_from_list(
        GAIT, [(0, 0.15, 0.12, 0.1), (1, 0.3, -0.05, 0.0), (0, 0.4, 0.1, -0.1),
         (1, 0.4, -0.08, 0.0)], start_shift_time=0.8, final_standing_time=0.0),
}


def _dense(zc, n=40001):
    return np.linspace(0.0, zc.duration, n)


@pytest.mark.parametrize("name", PLANS)
def test_zmp_equation_holds_exactly(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    t = _dense(zc)
    p = zc.zmp(t)
    c, cdd = zc.com(t)[:, :2], zc.com_acceleration(t)[:, :2]
    # Round-off only: the closed form satisfies cddot = w^2 (c - p) identically.
    assert np.abs(p - (c - cdd / zc.omega ** 2)).max() < 1e-9
    assert_allclose(zc.com(t)[:, 2], GAIT.com_height)


@pytest.mark.parametrize("name", PLANS)
def test_continuity_at_every_boundary(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    tb = zc.boundary_times
    # A 1e-12 s step moves c by |cdot| 1e-12 and cdot by |cddot| 1e-12 (< 1e-11).
    assert np.abs(zc.com(tb - 1e-12) - zc.com(tb)).max() < 1e-9
    assert np.abs(zc.com_velocity(tb - 1e-12) - zc.com_velocity(tb)).max() < 1e-9


@pytest.mark.parametrize("name", PLANS)
def test_starts_and_stops_at_rest_over_the_feet_midpoints(name):
    plan = PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    shifts = {p.kind: p for p in plan.phases}
    ends = np.array([0.0, shifts[PhaseKind.START_SHIFT].t_start,
                     shifts[PhaseKind.STOP_SHIFT].t_end, zc.duration])
    c, v = zc.com(ends), zc.com_velocity(ends)
    assert_allclose(v, 0.0, atol=1e-9)
    assert_allclose(c[:2, :2], [plan.initial_midpoint()] * 2, atol=1e-9)
    assert_allclose(c[2:, :2], [plan.final_midpoint()] * 2, atol=1e-9)
    assert_allclose(zc.zmp(ends[[0, -1]]), [plan.initial_midpoint(), plan.final_midpoint()],
                    atol=1e-12)


@pytest.mark.parametrize("name", ["straight_20", "turning", "sideways"])
def test_derivatives_match_finite_differences(name):
    zc = plan_zmp_and_com(PLANS[name](), GAIT)
    t = np.linspace(0.01, zc.duration - 0.01, 3001)
    h = 1e-6
    lo, hi = t - h, t + h
    # Skip samples whose stencil straddles a boundary (acceleration jumps there).
    tb = zc.boundary_times
    keep = np.abs(t[:, None] - tb[None, :]).min(axis=1) > 2 * h
    dc = (zc.com(hi) - zc.com(lo)) / (2 * h)
    dv = (zc.com_velocity(hi) - zc.com_velocity(lo)) / (2 * h)
    assert_allclose(dc[keep], zc.com_velocity(t)[keep], atol=1e-7)
    assert_allclose(dv[keep], zc.com_acceleration(t)[keep], atol=1e-5)


def test_steady_middle_is_the_papers_periodic_solution():
    plan = straight_walk(GAIT, 20)
    zc = plan_zmp_and_com(plan, GAIT)
    # Single support j + 1 is the paper's period j: it starts at kT + t_d of Eq. (4)-(13).
    t_shift = plan.steps[1].liftoff_time - GAIT.double_support_change_time
    t_paper = np.linspace(4.0, 15.0, 44001)[:-1] * GAIT.step_period
    tau = np.mod(t_paper, GAIT.step_period)
    t_d = GAIT.double_support_change_time
    # The ZMP jumps at t_d and T - t_d: leave out samples within round-off of a jump.
    t_paper = t_paper[(np.abs(tau - t_d) > 1e-9) & (np.abs(tau - (1 - t_d)) > 1e-9)]
    ref = periodic_reference(GAIT, t_paper)
    t = t_paper + t_shift
    assert np.abs(zc.com(t)[:, :2] - ref.com).max() < 1e-6
    assert np.abs(zc.com_velocity(t)[:, :2] - ref.com_velocity).max() < 1e-6
    assert np.abs(zc.zmp(t) - ref.zmp).max() < 1e-6


def test_interior_double_support_is_the_papers():
    zc = plan_zmp_and_com(straight_walk(GAIT, 6), GAIT)
    for seg in zc.segments:
        if seg.kind == PhaseKind.DOUBLE_SUPPORT:
            assert_allclose(seg.a, 0.0, atol=1e-15)  # c = p, linear, cddot = 0
            assert_allclose(seg.b, 0.0, atol=1e-15)
            tm = 0.5 * (seg.t_start + seg.t_end)
            assert_allclose(zc.com_acceleration([tm]), 0.0, atol=1e-15)
            assert_allclose(zc.zmp([tm]), zc.com([tm])[:, :2], atol=1e-15)


def _inside_sole(point, pose, margin=1e-12):
    x, y, yaw = pose
    d = np.asarray(point) - (x, y)
    c, s = np.cos(yaw), np.sin(yaw)
    local = (c * d[0] + s * d[1], -s * d[0] + c * d[1])
    return abs(local[0]) <= SOLE_LENGTH / 2 + margin and abs(local[1]) <= SOLE_WIDTH / 2 + margin


def _corners(pose):
    x, y, yaw = pose
    c, s = np.cos(yaw), np.sin(yaw)
    return [(x + c * u - s * v, y + s * u + c * v)
            for u in (-SOLE_LENGTH / 2, SOLE_LENGTH / 2)
            for v in (-SOLE_WIDTH / 2, SOLE_WIDTH / 2)]


def _inside_hull(point, points):
    pts = sorted(set(points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    hull = []
    for seq in (pts, pts[::-1]):  # Andrew's monotone chain, counter-clockwise
        part = []
        for q in seq:
            while len(part) >= 2 and cross(part[-2], part[-1], q) <= 0:
                part.pop()
            part.append(q)
        hull += part[:-1]
    return all(cross(hull[i], hull[(i + 1) % len(hull)], point) >= -1e-12
               for i in range(len(hull)))


@pytest.mark.parametrize("name", PLANS)
def test_zmp_inside_the_support_polygon(name):
    plan = PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    t = np.linspace(0.0, zc.duration, 1501)
    phase = zc.support_phase(t)
    assert_allclose(phase, plan.support_phase(t))
    for ti, p, ph in zip(t, zc.zmp(t), phase):
        stance = plan.stance_poses(ti)
        if ph == 0:
            assert _inside_hull(tuple(p), [q for pose in stance.values() for q in _corners(pose)])
        else:
            (pose,) = stance.values()
            assert _inside_sole(p, pose)
            assert_allclose(p, pose[:2], atol=1e-15)  # at the sole center


def test_stand_only_plan_does_not_move():
    zc = plan_zmp_and_com(straight_walk(GAIT, 0), GAIT)
    t = _dense(zc, 1001)
    assert_allclose(zc.com(t)[:, :2], 0.0, atol=1e-15)
    assert_allclose(zc.com_velocity(t), 0.0, atol=1e-15)
    assert_allclose(zc.zmp(t), 0.0, atol=1e-15)


def test_out_of_range_times_are_at_rest():
    zc = plan_zmp_and_com(straight_walk(GAIT, 3), GAIT)
    c = zc.com([-5.0, zc.duration + 100.0])
    assert_allclose(c[:, :2], [[0.0, 0.0], zc.plan.final_midpoint()], atol=1e-9)
    assert np.all(np.isfinite(zc.com_velocity([1e6])))


@pytest.mark.parametrize("name", PLANS)
def test_sweep_solves_the_dense_system(name):
    plan = PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    A, rhs, free = zc.continuity_system()
    n = len(plan.steps)
    assert A.shape[0] == A.shape[1] == (4 * n + 4 if n else 6)
    x = zc.parameters().reshape(-1, 2)[free]
    assert np.abs(A @ x - rhs).max() < 1e-12
    dense = plan_zmp_and_com(plan, GAIT, method="dense")
    assert_allclose(zc.parameters(), dense.parameters(), atol=1e-12)


def test_system_is_well_conditioned():
    # Speed is measured by `drake-walk bench`, not asserted here.
    plan = straight_walk(GAIT, 100)
    zc = plan_zmp_and_com(plan, GAIT)
    assert zc.condition_number() < 1e2  # ~19 with the paper's values, for any length


def test_rejects_bad_input():
    with pytest.raises(InputError, match="FootstepPlan"):
        plan_zmp_and_com([(0, 0.1, 0.09, 0)], GAIT)
    with pytest.raises(InputError, match="method"):
        plan_zmp_and_com(straight_walk(GAIT, 2), GAIT, method="lqr")
    with pytest.raises(InputError, match="com_height"):
        plan_zmp_and_com(straight_walk(GAIT, 2), GaitParameters(com_height=-1.0))


def test_scalar_sample_equals_the_vectorised_plan():
    """ZmpComPlan.sample (the planners' per-tick path) against the array methods."""
    from drake_walk.gait.footsteps import turning_walk
    gait = GaitParameters()
    plan = plan_zmp_and_com(turning_walk(gait, 6, 0.2), gait)
    for t in np.linspace(-0.5, plan.duration + 0.5, 997):
        sample = plan.sample(t)
        np.testing.assert_allclose(sample.zmp, plan.zmp(t)[0], atol=1e-14)
        np.testing.assert_allclose(sample.com, plan.com(t)[0], atol=1e-14)
        np.testing.assert_allclose(sample.com_velocity, plan.com_velocity(t)[0], atol=1e-13)
        np.testing.assert_allclose(sample.com_acceleration, plan.com_acceleration(t)[0],
                                   atol=1e-12)
        assert sample.support_phase == plan.support_phase(t)[0]


TIMING_PLANS = {
    **PLANS,
    "straight_100": lambda: straight_walk(GAIT, 100),
    "no_stands": lambda: straight_walk(GAIT, 4, initial_standing_time=0.0,
                                       final_standing_time=0.0),
    "odd_timing": lambda: turning_walk(GAIT, 7, 0.1, initial_standing_time=0.3,
                                       start_shift_time=0.37, stop_shift_time=0.61,
                                       final_standing_time=1.3),
    "stand_no_stands": lambda: straight_walk(GAIT, 0, initial_standing_time=0.0,
                                             final_standing_time=0.0),
}


@pytest.mark.parametrize("name", TIMING_PLANS)
def test_vectorised_timeline_is_the_plans_phases(name):
    """The sweep builds its segment arrays with numpy, not from plan.phases: they must be
    the phases bit for bit (times, kinds, supports), so boundaries agree exactly."""
    plan = TIMING_PLANS[name]()
    zc = plan_zmp_and_com(plan, GAIT)
    phases = plan.phases
    assert [s.kind for s in zc.segments] == [p.kind for p in phases]
    assert [s.support for s in zc.segments] == [p.support for p in phases]
    np.testing.assert_array_equal(zc._starts, [p.t_start for p in phases])
    np.testing.assert_array_equal(zc._h, [p.t_end - p.t_start for p in phases])
    dense = plan_zmp_and_com(plan, GAIT, method="dense")
    np.testing.assert_array_equal(zc._starts, dense._starts)
    np.testing.assert_array_equal(zc._h, dense._h)
    np.testing.assert_array_equal(zc._supports, dense._supports)


@pytest.mark.parametrize("name", TIMING_PLANS)
def test_fast_path_equals_the_dense_solve(name):
    """The vectorised sweep against the independent dense path (plan.phases read one by
    one, np.linalg.solve), to 1e-12, including long plans and unusual timing."""
    plan = TIMING_PLANS[name]()
    fast = plan_zmp_and_com(plan, GAIT)
    dense = plan_zmp_and_com(plan, GAIT, method="dense")
    assert_allclose(fast.parameters(), dense.parameters(), rtol=0, atol=1e-12)
    A, rhs, free = fast.continuity_system()
    assert np.abs(A @ fast.parameters().reshape(-1, 2)[free] - rhs).max() < 1e-12
    t = np.linspace(-0.1, fast.duration + 0.1, 5001)
    for method in ("zmp", "com", "com_velocity", "com_acceleration"):
        assert_allclose(getattr(fast, method)(t), getattr(dense, method)(t), rtol=0,
                        atol=1e-12)


def test_scalar_time_paths_equal_the_array_paths():
    """zmp/com/com_velocity/com_acceleration take a scalar path for a float or int t."""
    plan = plan_zmp_and_com(turning_walk(GAIT, 5, -0.2), GAIT)
    times = [*np.linspace(-0.5, plan.duration + 0.5, 499).tolist(), 0, 3,
             float(plan.boundary_times[4]), np.float64(2.25)]
    for t in times:
        for method in ("zmp", "com", "com_velocity", "com_acceleration"):
            scalar = getattr(plan, method)(t)
            array = getattr(plan, method)(np.array([t], dtype=float))
            assert scalar.shape == array.shape
            assert_allclose(scalar, array, rtol=0, atol=1e-13)
