"""Pure math: footstep plans, their timeline and the generators."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import (
    Footstep,
    FootstepPlan,
    PhaseKind,
    Side,
    SupportPhase,
    footstep_array,
    footstep_plan_from_list,
    sideways_walk,
    straight_walk,
    turning_walk,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.gait.periodic import periodic_footsteps

GAIT = GaitParameters()


def test_straight_walk_footprints_match_the_periodic_pattern():
    plan = straight_walk(GAIT, 6)
    rows = footstep_array(plan)
    assert rows.shape == (8, 4)
    assert_allclose(rows[:2], [[0, 0, 0.09, 0], [1, 0, -0.09, 0]])
    # Landing j (j < last) is the support foot of the paper's period j.
    assert_allclose(rows[2:7], periodic_footsteps(GAIT, 5), atol=1e-15)
    # The last step brings the swing foot beside the other one.
    assert_allclose(rows[7], [1, 0.9, -0.09, 0], atol=1e-15)
    assert_allclose(plan.final_midpoint(), [0.9, 0.0], atol=1e-15)


def test_timeline_durations_and_step_timing():
    plan = straight_walk(GAIT, 3)
    T, t_d = GAIT.step_period, GAIT.double_support_change_time
    kinds = [p.kind for p in plan.phases]
    assert kinds == [PhaseKind.INITIAL_STAND, PhaseKind.START_SHIFT,
                     PhaseKind.SINGLE_SUPPORT, PhaseKind.DOUBLE_SUPPORT,
                     PhaseKind.SINGLE_SUPPORT, PhaseKind.DOUBLE_SUPPORT,
                     PhaseKind.SINGLE_SUPPORT, PhaseKind.STOP_SHIFT, PhaseKind.FINAL_STAND]
    for a, b in zip(plan.phases[:-1], plan.phases[1:]):
        assert a.t_end == pytest.approx(b.t_start, abs=1e-15)
    assert plan.start_shift_time == T / 2 and plan.stop_shift_time == T / 2
    assert plan.duration == pytest.approx(0.5 + 0.5 + 3 * T - 2 * t_d + 0.5 + 0.5)
    for j, step in enumerate(plan.steps):
        assert step.liftoff_time == pytest.approx(1.0 + j * T)
        assert step.touchdown_time - step.liftoff_time == pytest.approx(T - 2 * t_d)
    # Left swings first: right supports the first single support.
    assert [s.side for s in plan.steps] == [Side.LEFT, Side.RIGHT, Side.LEFT]
    support = plan.support_phase(np.array([0.2, 0.7, 1.4, 1.85, 2.4, 2.9, 3.4, 4.0, 4.6]))
    assert support.tolist() == [0, 0, 2, 0, 1, 0, 2, 0, 0]


def test_stance_and_foot_poses():
    plan = straight_walk(GAIT, 3)
    assert set(plan.stance_poses(1.4)) == {Side.RIGHT}
    assert plan.stance_poses(1.4)[Side.RIGHT] == (0.0, -0.09, 0.0)
    both = plan.stance_poses(1.9)
    assert_allclose(both[Side.LEFT], (0.1, 0.09, 0.0))
    assert_allclose(both[Side.RIGHT], (0.0, -0.09, 0.0))
    assert plan.foot_poses(1.4)[Side.LEFT] == (0.0, 0.09, 0.0)  # the footprint it left
    assert plan.phase_at(2.4).support == SupportPhase.LEFT


def test_first_swing_right_mirrors():
    plan = straight_walk(GAIT, 4, first_swing=Side.RIGHT)
    rows = footstep_array(plan)
    assert rows[2:, 0].tolist() == [1, 0, 1, 0]
    assert_allclose(rows[2:, 2], [-0.09, 0.09, -0.09, 0.09])


def test_zero_and_one_step_plans():
    stand = straight_walk(GAIT, 0)
    assert stand.steps == ()
    assert [p.kind for p in stand.phases] == [PhaseKind.INITIAL_STAND, PhaseKind.START_SHIFT,
                                              PhaseKind.STOP_SHIFT, PhaseKind.FINAL_STAND]
    one = straight_walk(GAIT, 1)
    assert_allclose(footstep_array(one)[2], [0, 0, 0.09, 0])  # steps in place


def test_turning_walk_turns_and_alternates():
    psi = 0.2
    plan = turning_walk(GAIT, 6, psi)
    rows = footstep_array(plan)
    assert_allclose(rows[2:7, 3], psi * np.arange(1, 6))
    assert rows[7, 3] == pytest.approx(rows[6, 3])  # last step: beside the other foot
    assert_allclose(np.diff(rows[2:, 0]) ** 2, 1)  # alternating sides
    # Feet of a pair are 2A apart across the heading.
    last = rows[6:8]
    assert np.hypot(*(last[0, 1:3] - last[1, 1:3])) == pytest.approx(2 * GAIT.half_step_width)
    assert_allclose(footstep_array(turning_walk(GAIT, 5, 0.0)),
                    footstep_array(straight_walk(GAIT, 5)))
    with pytest.raises(InputError, match="yaw_per_step"):
        turning_walk(GAIT, 4, 1.0)


def test_sideways_walk():
    plan = sideways_walk(GAIT, 4, 0.05)
    rows = footstep_array(plan)
    assert rows[2:, 0].tolist() == [0, 1, 0, 1]  # leading (left) foot first
    assert_allclose(rows[2:, 2], [0.14, -0.04, 0.19, 0.01])
    assert_allclose(rows[:, 1], 0.0)
    right = sideways_walk(GAIT, 3, -0.05)
    assert right.steps[0].side == Side.RIGHT
    assert right.steps[-1].y == pytest.approx(right.steps[0].y)  # odd count: closes in place
    with pytest.raises(InputError, match="step_width"):
        sideways_walk(GAIT, 2, math.nan)


def test_from_list_builds_and_validates():
    rows = [(0, 0.1, 0.09, 0.0), (Side.RIGHT, 0.2, -0.09, 0.1)]
    plan = footstep_plan_from_list(GAIT, rows, initial_standing_time=0.2)
    assert plan.steps[1].side == Side.RIGHT and plan.steps[1].yaw == 0.1
    assert plan.steps[0].liftoff_time == pytest.approx(0.2 + 0.5)
    with pytest.raises(InputError, match="empty"):
        footstep_plan_from_list(GAIT, [])
    with pytest.raises(InputError, match=r"steps\[1\].side = LEFT: sides must alternate"):
        footstep_plan_from_list(GAIT, [(0, 0.1, 0.09, 0), (0, 0.2, 0.09, 0)])
    with pytest.raises(InputError, match=r"rows\[0\]"):
        footstep_plan_from_list(GAIT, [(0, math.nan, 0.09, 0)])
    with pytest.raises(InputError, match=r"rows\[0\].side"):
        footstep_plan_from_list(GAIT, [(2, 0.1, 0.09, 0)])
    with pytest.raises(InputError, match=r"rows\[0\]"):
        footstep_plan_from_list(GAIT, [(0, 0.1, 0.09)])
    with pytest.raises(InputError, match="initial_left"):
        footstep_plan_from_list(GAIT, rows, initial_left=(0, math.inf, 0))
    with pytest.raises(InputError, match="yaw"):
        footstep_plan_from_list(GAIT, [(0, 0.1, 0.09, 2.0)])
    with pytest.raises(InputError, match="timing argument"):
        footstep_plan_from_list(GAIT, rows, standing=1.0)


@pytest.mark.parametrize("steps", [-1, 2.5, True, "3"])
def test_generators_reject_bad_counts(steps):
    with pytest.raises(InputError, match="steps"):
        straight_walk(GAIT, steps)


def test_plan_rejects_bad_timing():
    left, right = (0, 0.09, 0), (0, -0.09, 0)
    with pytest.raises(InputError, match="start_shift_time"):
        FootstepPlan(left, right, start_shift_time=0.0)
    with pytest.raises(InputError, match="initial_standing_time"):
        FootstepPlan(left, right, initial_standing_time=-1.0)
    with pytest.raises(InputError, match="double_support_change_time"):
        FootstepPlan(left, right, double_support_change_time=0.5)
    with pytest.raises(InputError, match="step_period"):
        FootstepPlan(left, right, step_period=math.nan)
    with pytest.raises(InputError, match="Footstep"):
        FootstepPlan(left, right, steps=((0, 0.1, 0.1, 0),))
    # A zero-length stand is dropped from the timeline.
    plan = FootstepPlan(left, right, steps=(Footstep(Side.LEFT, 0.1, 0.09, 0.0),),
                        initial_standing_time=0.0)
    assert plan.phases[0].kind == PhaseKind.START_SHIFT
