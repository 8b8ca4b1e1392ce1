"""Pure math: exact replanning, footsteps from a walk command, an online walk."""

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait import (
    Footstep,
    FootstepPlan,
    GaitParameters,
    Side,
    SupportPhase,
    plan_zmp_and_com,
    straight_walk,
)
from drake_walk.gait.online_footsteps import (
    StepLimits,
    integrate_pose,
    separate_feet,
    sole_corners_in,
    steps_ahead,
)
from drake_walk.gait.footsteps import place_on_terrain
from drake_walk.gait.online_walk import (
    START_RETRY_PERIODS,
    KnownTerrain,
    advance_walk,
    initial_walk_state,
    is_standing,
)
from drake_walk.gait.parameters import GRAVITY
from drake_walk.gait.replanning import continuity_jump, replan_zmp_and_com

GAIT = GaitParameters()
SOLE_LENGTH, SOLE_WIDTH = 0.22, 0.12  # [m], the default robot's soles
LIMITS = StepLimits.for_robot([(SOLE_LENGTH, SOLE_WIDTH)] * 2, GAIT)
DT = 0.005  # [s], the control period


def _from_liftoff(plan: FootstepPlan, j: int, steps) -> FootstepPlan:
    """The feet of `plan` at step j's liftoff and `steps` from there, in absolute time."""
    t0 = plan.steps[j].liftoff_time
    feet = plan.foot_poses(t0)
    return FootstepPlan(feet[Side.LEFT], feet[Side.RIGHT], tuple(steps),
                        initial_standing_time=t0 / 2, start_shift_time=t0 / 2,
                        final_standing_time=plan.final_standing_time)


def _check_exact(zc, t0):
    """The closed form holds on [t0, end]: p = c - cddot / w^2, c and cdot continuous
    at every boundary, at rest at the end."""
    t = np.linspace(t0, zc.duration, 20001)
    p = zc.zmp(t)
    c, cdd = zc.com(t)[:, :2], zc.com_acceleration(t)[:, :2]
    assert np.abs(p - (c - cdd / zc.omega ** 2)).max() < 1e-9
    tb = zc.boundary_times
    tb = tb[tb > t0]
    assert np.abs(zc.com(tb - 1e-12) - zc.com(tb)).max() < 1e-9
    assert np.abs(zc.com_velocity(tb - 1e-12) - zc.com_velocity(tb)).max() < 1e-9
    assert np.abs(zc.com_velocity(zc.duration)).max() < 1e-12
    assert_allclose(zc.com(zc.duration)[0, :2], zc.plan.final_midpoint(), atol=1e-12)


@pytest.mark.parametrize("j, delay", [(0, 0.0), (2, 0.0), (3, 0.3)])
def test_replan_with_the_same_footsteps_is_the_plan_itself(j, delay):
    # The state of the plan at a time of its single support, replanned over the same
    # footsteps, must give back the plan (offset 0): the replan solves the same system.
    plan = straight_walk(GAIT, 6)
    zc = plan_zmp_and_com(plan, GAIT)
    t_r = plan.steps[j].liftoff_time + delay
    s = zc.sample(t_r)
    replan = replan_zmp_and_com(_from_liftoff(plan, j, plan.steps[j:]), GAIT, t_r,
                                s.com, s.com_velocity)
    assert np.abs(replan.zmp_offset).max() < 1e-12
    t = np.linspace(t_r, zc.duration, 5001)
    assert np.abs(replan.plan.com(t) - zc.com(t)).max() < 1e-12
    assert np.abs(replan.plan.zmp(t) - zc.zmp(t)).max() < 1e-12


NEW_STEPS = {
    # From step 2's liftoff (left swings, right supports at x = 0.3): ...
    "backward": [(0, 0.1, 0.09, 0.0), (1, -0.1, -0.09, 0.0), (0, -0.1, 0.09, 0.0)],
    "turn": [(0, 0.5, 0.09, 0.3), (1, 0.6, -0.05, 0.6), (0, 0.6, 0.13, 0.6)],
    "sideways": [(0, 0.5, 0.2, 0.0), (1, 0.5, -0.09 + 0.11, 0.0),
                 (0, 0.5, 0.2, 0.0)],
    "stop_now": [(0, 0.3, 0.09, 0.0)],
}


@pytest.mark.parametrize("name", NEW_STEPS)
def test_replan_to_new_footsteps_is_exact_continuous_and_ends_at_rest(name):
    plan = straight_walk(GAIT, 8)
    zc = plan_zmp_and_com(plan, GAIT)
    j = 2
    t_r = plan.steps[j].liftoff_time
    s = zc.sample(t_r)
    steps = [Footstep(Side(side), x, y, yaw) for side, x, y, yaw in NEW_STEPS[name]]
    replan = replan_zmp_and_com(_from_liftoff(plan, j, steps), GAIT, t_r, s.com,
                                s.com_velocity)
    assert continuity_jump(zc, replan.plan, t_r) <= 1e-9
    _check_exact(replan.plan, t_r)
    # The ZMP stays in the support sole (right foot at x = 0.3, y = -0.09): the offset
    # is what the change costs the divergent component, a few millimetres.
    assert_allclose(replan.support_center, [0.3, -0.09], atol=1e-12)
    assert np.abs(replan.zmp_offset).max() < 0.02
    single = replan.plan.support_phase(np.linspace(t_r, t_r + 0.79, 50))
    assert np.all(single == SupportPhase.RIGHT)


def test_replan_refuses_a_time_outside_the_first_single_support():
    plan = straight_walk(GAIT, 4)
    zc = plan_zmp_and_com(plan, GAIT)
    sub = _from_liftoff(plan, 1, plan.steps[1:])
    s = zc.sample(1.0)
    for t in (plan.steps[1].liftoff_time - 0.1, plan.steps[1].touchdown_time - 0.05,
              math.nan):
        with pytest.raises(InputError, match="t_replan"):
            replan_zmp_and_com(sub, GAIT, t, s.com, s.com_velocity)


def test_integrate_pose_is_exact_on_an_arc():
    # A quarter turn at radius r = v / w: from the origin heading +x to (r, r, pi/2).
    v, w = 0.2, 0.3
    end = integrate_pose((0, 0, 0), (v, 0, w), (math.pi / 2) / w)
    assert_allclose(end, [v / w, v / w, math.pi / 2], atol=1e-12)
    # Many small steps give the same (the reference integrates tick by tick).
    pose = np.zeros(3)
    for _ in range(1000):
        pose = integrate_pose(pose, (v, 0.05, w), 0.005)
    assert_allclose(pose, integrate_pose((0, 0, 0), (v, 0.05, w), 5.0), atol=1e-12)


def test_limits_come_from_the_soles_and_gait_and_clip_commands():
    assert LIMITS.max_forward_step == pytest.approx(0.22)  # max(2B, sole length)
    assert LIMITS.max_backward_step == pytest.approx(0.11)
    assert LIMITS.max_lateral_step == pytest.approx(SOLE_WIDTH)
    # The largest relative yaw at the nominal width that keeps the inner corners
    # `clearance` apart.
    corners = sole_corners_in((0, 0, 0), (0, 2 * GAIT.half_step_width, LIMITS.max_yaw_step),
                              SOLE_LENGTH, SOLE_WIDTH)
    assert corners[:, 1].min() == pytest.approx(SOLE_WIDTH / 2 + LIMITS.clearance)
    clipped = LIMITS.clip([1.0, -1.0, math.nan], GAIT.step_period)
    assert_allclose(clipped, [0.22, -0.06, 0.0])
    assert_allclose(LIMITS.clip([-1.0, 0.01, -5.0], 1.0), [-0.11, 0.01,
                                                           -LIMITS.max_yaw_step])


def test_a_landing_never_crosses_the_other_foot():
    right = np.array([0.0, -0.09, 0.0])
    # A left landing asked on the right of the right foot is moved out to the left.
    landing = separate_feet((0.05, -0.2, 0.2), right, Side.LEFT, LIMITS)
    corners = sole_corners_in(right, landing, SOLE_LENGTH, SOLE_WIDTH)
    assert corners[:, 1].min() >= SOLE_WIDTH / 2 + LIMITS.clearance - 1e-12
    ok = (0.2, 0.09, 0.0)
    assert_allclose(separate_feet(ok, right, Side.LEFT, LIMITS), ok)


def test_steps_ahead_straight_is_the_paper_pattern_and_zero_closes():
    feet = {Side.LEFT: (0.0, 0.09, 0.0), Side.RIGHT: (0.0, -0.09, 0.0)}
    # From standing at t = 0, first liftoff at T/2: landings at B, 3B, 5B, then closing.
    steps = steps_ahead(feet, Side.LEFT, (0, 0, 0), (0.2, 0, 0), 0.5, 0.0, 1.0, LIMITS,
                        preview_steps=3)
    assert [s.side for s in steps] == [Side.LEFT, Side.RIGHT, Side.LEFT, Side.RIGHT]
    assert_allclose([s.x for s in steps], [0.1, 0.3, 0.5, 0.5], atol=1e-12)
    assert_allclose([s.y for s in steps], [0.09, -0.09, 0.09, -0.09], atol=1e-12)
    # Zero command, feet apart in x: the swing foot comes beside the reference, the
    # other closes; nothing more.
    feet = {Side.LEFT: (0.4, 0.09, 0.0), Side.RIGHT: (0.2, -0.09, 0.0)}
    steps = steps_ahead(feet, Side.RIGHT, (0.4, 0, 0), (0, 0, 0), 3.0, 3.0, 1.0, LIMITS)
    assert len(steps) == 1 and steps[0].side == Side.RIGHT
    assert_allclose(steps[0].pose, (0.4, -0.09, 0.0), atol=1e-12)


TOUR = [(1.0, (0.2, 0, 0)), (5.0, (0, 0, 0.3)), (9.0, (0, 0.05, 0)),
        (12.0, (-0.1, 0, 0)), (15.0, (0, 0, 0))]


def _run(schedule, duration, preview_steps=2):
    """The online walk ticked at DT under a command schedule; returns the states after
    each tick, the tick times and the pieces (time made, piece)."""
    state = initial_walk_state((0, 0.09, 0), (0, -0.09, 0), GAIT)
    pieces = [(0.0, state.piece)]
    t, times, states = 0.0, [], []
    while t < duration:
        command = np.zeros(3)
        for start, u in schedule:
            if start <= t + 1e-9:
                command = LIMITS.clip(u, GAIT.step_period)
        previous, report = state.piece, state.last_report
        state = advance_walk(state, t, DT, command, GAIT, LIMITS, preview_steps)
        if state.piece is not previous:
            pieces.append((t, state.piece))
            # A replan keeps the CoM at its liftoff, a start from rest at its tick.
            replanned = state.last_report is not report
            t_change = state.last_report.time if replanned else t
            assert continuity_jump(previous.plan, state.piece.plan, t_change) <= 1e-9
        times.append(t)
        states.append(state)
        t = round(t + DT, 9)
    return states, np.array(times), pieces


@pytest.fixture(scope="module")
def tour():
    return _run(TOUR, 20.0)


def test_tour_every_replan_is_accepted_and_continuous(tour):
    states, times, pieces = tour
    final = states[-1]
    assert final.rejected == 0
    assert final.replans >= 14  # one per liftoff
    assert final.max_jump <= 1e-9
    assert final.max_zmp_offset < 0.02
    # Tick to tick the planned CoM moves by at most |cdot| dt (no jump anywhere).
    com = np.array([s.piece.plan.sample(t).com for s, t in zip(states, times)])
    assert np.abs(np.diff(com, axis=0)).max() < 0.3 * DT * 1.5


def test_tour_ends_at_rest_where_the_command_took_it(tour):
    states, times, _ = tour
    final = states[-1]
    assert is_standing(final.piece, times[-1])
    s = final.piece.plan.sample(times[-1])
    assert np.abs(s.com_velocity).max() < 1e-12
    # The integrated command: 0.8 m forward, a 1.2 rad turn in place, 0.15 m to the
    # left and 0.3 m back in the turned frame.
    th = 1.2
    expected = np.array([0.8, 0.0]) + 0.15 * np.array([-math.sin(th), math.cos(th)]) \
        - 0.3 * np.array([math.cos(th), math.sin(th)])
    assert_allclose(final.reference[:2], expected, atol=0.01)
    assert_allclose(s.com[:2], final.reference[:2], atol=1e-9)


def test_tour_planned_zmp_stays_in_the_support_sole(tour):
    # Every piece, sampled where it is in force: in single support the planned ZMP is
    # inside the support sole (its center plus the replan's offset).
    _, _, pieces = tour
    for (t0, piece), (t1, _) in zip(pieces, pieces[1:] + [(20.0, None)]):
        t = np.arange(t0, t1, 0.01)
        support = piece.plan.support_phase(t)
        zmp = piece.plan.zmp(t)
        for k in np.flatnonzero(support != SupportPhase.DOUBLE):
            side = Side.LEFT if support[k] == SupportPhase.LEFT else Side.RIGHT
            foot = piece.footsteps.foot_poses(t[k])[side]
            c, s = math.cos(foot[2]), math.sin(foot[2])
            d = zmp[k] - foot[:2]
            assert abs(c * d[0] + s * d[1]) <= SOLE_LENGTH / 2 - 0.02
            assert abs(-s * d[0] + c * d[1]) <= SOLE_WIDTH / 2 - 0.02


def test_tour_planned_zmp_in_double_support_stays_between_the_feet(tour):
    # In double support the planned ZMP is the CoM (the paper's choice): inside the
    # convex hull of both soles at every sample of the tour.
    from drake_walk.analysis.walk_metrics import convex_hull, inside_polygon

    _, _, pieces = tour
    for (t0, piece), (t1, _) in zip(pieces, pieces[1:] + [(20.0, None)]):
        t = np.arange(t0, t1, 0.01)
        support = piece.plan.support_phase(t)
        zmp = piece.plan.zmp(t)
        for k in np.flatnonzero(support == SupportPhase.DOUBLE):
            feet = piece.footsteps.foot_poses(t[k])
            corners = np.vstack([sole_corners_in((0, 0, 0), feet[side], SOLE_LENGTH,
                                                 SOLE_WIDTH) for side in Side])
            assert inside_polygon(zmp[k], convex_hull(corners))


def test_a_stop_stands_within_two_steps_and_stays_at_rest():
    # Stop at 3.2 s, in a single support: at most two liftoffs after it.
    states, times, _ = _run([(0.5, (0.2, 0, 0)), (3.2, (0, 0, 0))], 9.0)
    final = states[-1]
    liftoffs = [s.liftoff_time for s in final.piece.footsteps.steps]
    assert sum(1 for t in liftoffs if t >= 3.2) <= 2
    rest = final.piece.rest_time
    assert rest < 3.2 + 3.4
    for state, t in zip(states, times):
        if t >= rest:
            assert np.abs(state.piece.plan.sample(t).com_velocity).max() < 1e-12


def test_walking_backwards_is_allowed_and_exact():
    gait = GaitParameters(half_step_length=-0.1)
    gait.validate()
    plan = straight_walk(gait, 6)
    assert plan.final_midpoint()[0] == pytest.approx(9 * -0.1)  # (2n - 3) B
    zc = plan_zmp_and_com(plan, gait)
    _check_exact(zc, 0.0)


def test_stop_and_go_backwards_restarts_from_rest_without_a_jump():
    schedule = [(0.5, (0.2, 0, 0)), (2.5, (0, 0, 0)), (7.0, (-0.1, 0, -0.2)),
                (9.0, (0, 0, 0))]
    states, times, pieces = _run(schedule, 15.0)
    final = states[-1]
    assert final.rejected == 0 and final.max_jump <= 1e-9
    # Stopped in between: a piece that ends at rest before the second start.
    starts = [t for t, piece in pieces if piece.next_step == 0 and piece.footsteps.steps]
    assert len(starts) == 2 and starts[1] >= 7.0
    com = np.array([s.piece.plan.sample(t).com for s, t in zip(states, times)])
    assert np.abs(np.diff(com, axis=0)).max() < 0.3 * DT
    assert is_standing(final.piece, times[-1])
    assert_allclose(final.piece.plan.sample(times[-1]).com[:2], final.reference[:2],
                    atol=1e-9)
    assert final.reference[0] < 0.4 + 1e-9  # it went back from where it stopped


RAMP_START, RAMP_SLOPE = 0.25, 0.1  # [m], rise over run: flat, then a ramp up


def ramp_height(x, y=0.0):
    return RAMP_SLOPE * max(float(x) - RAMP_START, 0.0)


def ramp_normal(x, y=0.0):
    return np.array([-RAMP_SLOPE if x > RAMP_START else 0.0, 0.0, 1.0])


def _on_the_ramp(plan: FootstepPlan) -> FootstepPlan:
    return place_on_terrain(plan, ramp_height, ramp_normal)


def _from_liftoff_on_terrain(plan: FootstepPlan, j: int, steps) -> FootstepPlan:
    """_from_liftoff, the feet keeping the surfaces they stand on."""
    t0 = plan.steps[j].liftoff_time
    surfaces = plan.foot_surfaces(t0)
    return dataclasses.replace(_from_liftoff(plan, j, steps),
                               initial_left_surface=surfaces[Side.LEFT],
                               initial_right_surface=surfaces[Side.RIGHT])


def _check_height_exact(zc, t0):
    """On [t0, end]: the 3D point-mass ZMP equation, c_z on the ODE of x and y, c_z and
    its velocity continuous, at rest h above the final soles, the feet pushing."""
    t = np.linspace(t0, zc.duration, 20001)
    c, cdd, p = zc.com(t), zc.com_acceleration(t), zc.zmp_3d(t)
    realised = c[:, :2] - (c[:, 2:] - p[:, 2:]) * cdd[:, :2] / (GRAVITY + cdd[:, 2:])
    assert np.abs(p[:, :2] - realised).max() < 1e-9
    assert np.abs(cdd[:, 2] - zc.omega ** 2 * (c[:, 2] - p[:, 2] - GAIT.com_height)
                  ).max() < 1e-9
    tb = zc.boundary_times
    tb = tb[tb > t0]
    assert np.abs(zc.com(tb - 1e-12) - zc.com(tb)).max() < 1e-9
    assert np.abs(zc.com_velocity(tb - 1e-12) - zc.com_velocity(tb)).max() < 1e-9
    assert zc.com(zc.duration)[0, 2] == pytest.approx(
        zc.plan.final_midpoint_height() + GAIT.com_height, abs=1e-12)
    assert np.abs(zc.com_velocity(zc.duration)).max() < 1e-12
    assert zc.min_vertical_force_ratio(t) > 0.5


@pytest.mark.parametrize("j, delay", [(0, 0.0), (2, 0.0), (3, 0.3), (5, 0.1)])
def test_replan_on_a_ramp_with_the_same_footsteps_is_the_plan_itself(j, delay):
    plan = _on_the_ramp(straight_walk(GAIT, 8))
    zc = plan_zmp_and_com(plan, GAIT)
    t_r = plan.steps[j].liftoff_time + delay
    s = zc.sample(t_r)
    replan = replan_zmp_and_com(_from_liftoff_on_terrain(plan, j, plan.steps[j:]), GAIT,
                                t_r, s.com, s.com_velocity)
    t = np.linspace(t_r, zc.duration, 5001)
    assert np.abs(replan.plan.com(t) - zc.com(t)).max() < 1e-12
    assert np.abs(replan.plan.zmp_3d(t) - zc.zmp_3d(t)).max() < 1e-12


@pytest.mark.parametrize("name", ["turn", "sideways", "backward"])
def test_replan_to_new_heights_ahead_is_exact_and_ends_at_rest_on_them(name):
    """New footsteps onto the ramp: the double support after the current single
    support absorbs the height change (replanning, "Height")."""
    plan = _on_the_ramp(straight_walk(GAIT, 8))
    zc = plan_zmp_and_com(plan, GAIT)
    j = 2
    t_r = plan.steps[j].liftoff_time
    s = zc.sample(t_r)
    steps = [Footstep(Side(side), x, y, yaw) for side, x, y, yaw in NEW_STEPS[name]]
    new = _on_the_ramp(_from_liftoff_on_terrain(plan, j, steps))
    replan = replan_zmp_and_com(new, GAIT, t_r, s.com, s.com_velocity)
    assert continuity_jump(zc, replan.plan, t_r) <= 1e-9
    _check_exact(replan.plan, t_r)
    _check_height_exact(replan.plan, t_r)
    # The horizontal replan does not depend on the heights, bit for bit.
    flat = replan_zmp_and_com(_from_liftoff(straight_walk(GAIT, 8), j, steps), GAIT, t_r,
                              s.com[:2], s.com_velocity[:2])
    assert np.array_equal(replan.plan.parameters(), flat.plan.parameters())
    # The new heights do change the vertical: the old plan ends elsewhere.
    assert abs(replan.plan.com(replan.plan.duration)[0, 2]
               - zc.com(zc.duration)[0, 2]) > 0.01


def test_replan_refuses_new_heights_with_no_double_support_ahead():
    plan = _on_the_ramp(straight_walk(GAIT, 8))
    zc = plan_zmp_and_com(plan, GAIT)
    t_r = plan.steps[2].liftoff_time
    s = zc.sample(t_r)
    last = _on_the_ramp(_from_liftoff_on_terrain(
        plan, 2, [Footstep(Side.LEFT, 0.9, 0.09, 0.0)]))  # far up the ramp, and stop
    with pytest.raises(InputError, match="no double support"):
        replan_zmp_and_com(last, GAIT, t_r, s.com, s.com_velocity)
    with pytest.raises(InputError, match=r"\(x, y, z\)"):
        replan_zmp_and_com(_on_the_ramp(_from_liftoff_on_terrain(plan, 2, plan.steps[2:])),
                           GAIT, t_r, s.com[:2], s.com_velocity[:2])


RAMP = KnownTerrain(_on_the_ramp, SOLE_LENGTH, SOLE_WIDTH)


def _walk(state, command, until: float, t: float = 0.0):
    states = [state]
    while t < until:
        state = advance_walk(state, t, DT, command, GAIT, LIMITS)
        states.append(state)
        t += DT
    return states, t


def test_an_online_walk_on_known_terrain_climbs_the_ramp_exactly():
    state = initial_walk_state((0.0, 0.09, 0.0), (0.0, -0.09, 0.0), GAIT, terrain=RAMP)
    states, t = _walk(state, (0.2, 0.0, 0.05), 8.0)
    states, t = _walk(states[-1], (0.0, 0.0, 0.0), t + 4.0, t)
    final = states[-1]
    assert final.replans >= 8 and final.rejected == 0
    assert final.max_jump <= 1e-9
    assert is_standing(final.piece, t)
    # Every landing on the ramp's surface, tilted with it; the CoM at rest h above the
    # final soles, which are well up the ramp.
    for step in final.piece.footsteps.steps:
        assert step.z == pytest.approx(ramp_height(step.x), abs=1e-12)
    feet = final.piece.footsteps
    assert feet.final_midpoint_height() > 0.08
    assert final.piece.plan.sample(t).com[2] == pytest.approx(
        feet.final_midpoint_height() + GAIT.com_height, abs=1e-9)
    _check_height_exact(final.piece.plan, final.piece.footsteps.steps[0].liftoff_time)


def test_an_online_walk_stands_where_the_terrain_refuses_its_landing():
    def refuse(plan):
        if plan.steps and max(step.x for step in plan.steps) > 0.6:
            raise InputError("the landing lies across an edge")
        return plan

    state = initial_walk_state((0.0, 0.09, 0.0), (0.0, -0.09, 0.0), GAIT,
                               terrain=KnownTerrain(refuse, SOLE_LENGTH, SOLE_WIDTH))
    states, t = _walk(state, (0.2, 0.0, 0.0), 10.0)
    final = states[-1]
    assert final.rejected >= 2 and "across an edge" in final.last_report.reason
    assert is_standing(final.piece, t)
    com = np.array([s.piece.plan.sample(k * DT).com for k, s in enumerate(states[1:])])
    assert np.abs(np.diff(com, axis=0)).max() < 0.3 * DT  # no jump on the way
    assert final.replans >= 1  # it walked up to there
    assert max(pose[0] for pose in final.piece.final_feet().values()) <= 0.6
    # Refused starts are retried every half step period, not at every tick.
    assert final.rejected <= 10.0 / (START_RETRY_PERIODS * GAIT.step_period) + 2


def test_online_footsteps_with_a_surface_of_their_own_are_refused():
    from drake_walk.gait.online_walk import replan_walk, start_walk
    state = initial_walk_state((0.0, 0.09, 0.0), (0.0, -0.09, 0.0), GAIT)
    climb = (Footstep(Side.LEFT, 0.2, 0.09, 0.0, z=0.1),)
    with pytest.raises(InputError, match="the known terrain gives each sole"):
        start_walk(state.piece, 0.5, state.reference, (0, 0, 0), GAIT, LIMITS,
                   footsteps=climb)
    walking = start_walk(state.piece, 0.5, state.reference, (0.1, 0, 0), GAIT, LIMITS)
    swing = walking.footsteps.steps[walking.next_step].side
    with pytest.raises(InputError, match="the known terrain gives each sole"):
        replan_walk(walking, state.reference, (0.1, 0, 0), GAIT, LIMITS,
                    footsteps=(Footstep(swing, 0.3, 0.09, 0.0, pitch=0.1),))
