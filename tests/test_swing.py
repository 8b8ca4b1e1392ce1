"""Pure math: swing-foot trajectories."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import (
    Side,
    footstep_plan_from_list,
    straight_walk,
    turning_walk,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.gait.swing import (
    SwingFootTrajectory,
    foot_state,
    height_profile,
    quintic_blend,
    swing_trajectories,
)

GAIT = GaitParameters()


def test_profiles():
    tau = np.array([0.0, 0.5, 1.0])
    s, ds = quintic_blend(tau)
    assert_allclose(s, [0, 0.5, 1])
    assert_allclose(ds[[0, 2]], 0)
    z, dz = height_profile(tau)
    assert_allclose(z, [0, 1, 0])
    assert_allclose(dz, 0, atol=1e-15)


@pytest.mark.parametrize("plan", [straight_walk(GAIT, 5), turning_walk(GAIT, 6, 0.25)])
def test_lands_on_footsteps_at_rest(plan):
    feet = swing_trajectories(plan, step_height=0.05)
    for step in plan.steps:
        foot = feet[step.side]
        for t in (step.liftoff_time, step.touchdown_time):
            sample = foot.evaluate(t)
            assert_allclose(sample.velocity, 0.0, atol=1e-15)
            assert_allclose(sample.yaw_rate, 0.0, atol=1e-15)
            assert_allclose(sample.position[0, 2], 0.0, atol=1e-15)
        landed = foot.evaluate(step.touchdown_time)
        assert_allclose(landed.position[0], (step.x, step.y, 0.0), atol=1e-15)
        assert landed.yaw[0] == pytest.approx(step.yaw, abs=1e-15)
        # The other foot does not move during this swing.
        other = feet[step.side.other()]
        t = np.linspace(step.liftoff_time, step.touchdown_time, 11)
        assert_allclose(other.evaluate(t).velocity, 0.0)


def test_max_height_is_step_height():
    plan = straight_walk(GAIT, 3)
    foot = SwingFootTrajectory(plan, Side.LEFT, step_height=0.07)
    step = plan.steps[0]
    t = np.linspace(step.liftoff_time, step.touchdown_time, 10001)
    z = foot.evaluate(t).position[:, 2]
    assert z.max() == pytest.approx(0.07, abs=1e-9)
    mid = 0.5 * (step.liftoff_time + step.touchdown_time)
    assert foot.evaluate(mid).position[0, 2] == pytest.approx(0.07, abs=1e-15)
    assert z.min() >= 0.0


def test_velocity_is_the_derivative_of_position():
    plan = footstep_plan_from_list(
        GAIT, [(0, 0.15, 0.12, 0.3), (1, 0.3, -0.05, -0.2), (0, 0.4, 0.1, 0.0)])
    h = 1e-6
    for side in Side:
        foot = SwingFootTrajectory(plan, side, step_height=0.05)
        t = np.linspace(0.0, plan.duration, 4001)
        lo, mid, hi = foot.evaluate(t - h), foot.evaluate(t), foot.evaluate(t + h)
        assert_allclose((hi.position - lo.position) / (2 * h), mid.velocity, atol=1e-6)
        assert_allclose((hi.yaw - lo.yaw) / (2 * h), mid.yaw_rate, atol=1e-6)


def test_pose_and_spatial_velocity():
    plan = turning_walk(GAIT, 4, 0.3)
    foot = SwingFootTrajectory(plan, Side.LEFT)
    step = plan.steps[0]
    t = 0.4 * step.liftoff_time + 0.6 * step.touchdown_time
    R, p = foot.pose(t)
    X = foot.pose_matrix(t)
    sample = foot.evaluate(t)
    assert_allclose(X[:3, :3], R)
    assert_allclose(X[:3, 3], p)
    assert_allclose(R[:2, 0], [np.cos(sample.yaw[0]), np.sin(sample.yaw[0])])
    assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    V = foot.spatial_velocity(t)  # [omega; v]
    assert_allclose(V[:3], [0, 0, sample.yaw_rate[0]])
    assert_allclose(V[3:], sample.velocity[0])
    assert V[2] != 0 and V[5] != 0


def test_at_rest_before_and_after():
    plan = straight_walk(GAIT, 2)
    foot = SwingFootTrajectory(plan, Side.RIGHT)
    before, after = foot.evaluate([-1.0, 0.0]), foot.evaluate([plan.duration, 1e3])
    assert_allclose(before.position, [[0, -0.09, 0]] * 2)
    assert_allclose(after.position, [[0.1, -0.09, 0]] * 2)
    assert_allclose(after.velocity, 0.0)


def test_rejects_bad_input():
    plan = straight_walk(GAIT, 2)
    with pytest.raises(InputError, match="step_height"):
        SwingFootTrajectory(plan, Side.LEFT, step_height=-0.01)
    with pytest.raises(InputError, match="side"):
        SwingFootTrajectory(plan, 3)
    with pytest.raises(InputError, match="plan"):
        SwingFootTrajectory(None, Side.LEFT)


def test_foot_state_matches_the_trajectory():
    plan = turning_walk(GAIT, 4, 0.3)
    step = plan.steps[1]
    t = 0.5 * (step.liftoff_time + step.touchdown_time) + 0.05
    state = foot_state(plan, step.side, t, 0.05)
    sample = SwingFootTrajectory(plan, step.side, 0.05).evaluate(t)
    assert_allclose(state.position, sample.position[0])
    assert_allclose(state.velocity, sample.velocity[0])
    assert state.yaw == sample.yaw[0] and state.yaw_rate == sample.yaw_rate[0]
    with pytest.raises(InputError, match="side"):
        foot_state(plan, "up", t)


def test_scalar_state_equals_the_vectorised_trajectory():
    """SwingFootTrajectory.state_at (the planner's per-tick path) against evaluate."""
    from drake_walk.gait.footsteps import turning_walk
    from drake_walk.gait.parameters import GaitParameters
    from drake_walk.gait.swing import SwingFootTrajectory
    plan = turning_walk(GaitParameters(), 5, 0.3)
    for side in Side:
        trajectory = SwingFootTrajectory(plan, side, 0.06)
        for t in np.linspace(-0.2, plan.duration + 0.2, 1003):
            state, sample = trajectory.state_at(t), trajectory.evaluate(t)
            np.testing.assert_allclose(state.position, sample.position[0], atol=1e-14)
            np.testing.assert_allclose(state.velocity, sample.velocity[0], atol=1e-13)
            assert abs(state.yaw - sample.yaw[0]) < 1e-14
            assert abs(state.yaw_rate - sample.yaw_rate[0]) < 1e-13
