"""Pure math: swing-foot trajectories."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import (
    Side,
    footstep_plan_from_list,
    place_on_terrain,
    straight_walk,
    turning_walk,
)
from drake_walk.gait.parameters import GaitParameters
from drake_walk.gait.swing import (
    EDGE_CLEARANCE,
    SwingFootTrajectory,
    foot_state,
    height_profile,
    quintic_blend,
    rotation_rpy,
    swing_clearance,
    swing_trajectories,
)

GAIT = GaitParameters()
A = GAIT.half_step_width
SOLE_LENGTH, SOLE_WIDTH = 0.22, 0.12  # [m], the sole rectangle
RISE, RUN, FIRST_RISER = 0.12, 0.25, 0.4  # [m], stairs up
SLOPE = 0.15  # the ramp's rise over run


def stairs_height(x, y=0.0):
    """Three steps up from x = FIRST_RISER, then a long landing [m]."""
    steps = np.floor((np.asarray(x, dtype=float) - FIRST_RISER) / RUN) + 1
    return RISE * np.clip(steps, 0, 3)


def stairs_up_and_down():
    """Step-to: both feet on each tread up, then back down (the same treads)."""
    centers = [0.15, *(FIRST_RISER + RUN * (k + 0.5) for k in range(3))]
    centers += centers[-2::-1]
    rows = [(side, x, A if side == 0 else -A, 0.0, float(stairs_height(x)))
            for x in centers for side in (0, 1)]
    return footstep_plan_from_list(GAIT, rows)


def ramp_plan():
    normal = np.array([-SLOPE, 0.0, 1.0])
    return place_on_terrain(turning_walk(GAIT, 6, 0.15), lambda x, y: SLOPE * x,
                            lambda x, y: normal)


class StraightLineSwing(SwingFootTrajectory):
    """A naive swing between heights (for the clearance check to catch): the flat
    swing's horizontal quintic with the height blended by the same quintic plus the
    bump, so the toe meets the riser early in the swing."""

    def evaluate(self, t):
        sample = SwingFootTrajectory.evaluate(self, t)
        j = np.clip(np.searchsorted(self._liftoff, sample.t, side="right") - 1, 0, None)
        tau = np.clip((sample.t - self._liftoff[j])
                      / (self._touchdown[j] - self._liftoff[j]), 0.0, 1.0)
        swinging = (sample.t >= self._liftoff[j]) & (sample.t < self._touchdown[j])
        poses = np.vstack([self._initial, self._to])
        s, _ = quintic_blend(tau)
        bump, _ = height_profile(tau)
        xy = poses[j, :2] + s[:, None] * (poses[j + 1, :2] - poses[j, :2])
        z0, z1 = self._surfaces[j, 0], self._surfaces[j + 1, 0]
        sample.position[swinging, :2] = xy[swinging]
        sample.position[swinging, 2] = (z0 + (z1 - z0) * s + self.step_height * bump)[
            swinging]
        return sample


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


# ----- between heights ---------------------------------------------------------------------


@pytest.mark.parametrize("plan", [straight_walk(GAIT, 5), turning_walk(GAIT, 6, 0.25)])
def test_level_soles_at_one_height_swing_as_on_flat_ground(plan):
    """The flat swing, lifted: x, y, yaw and the velocities bit for bit."""
    raised = place_on_terrain(plan, lambda x, y: 0.3)
    for side in Side:
        flat, high = SwingFootTrajectory(plan, side), SwingFootTrajectory(raised, side)
        assert flat.flat and not high.flat
        t = np.linspace(-0.1, plan.duration + 0.1, 3001)
        a, b = flat.evaluate(t), high.evaluate(t)
        np.testing.assert_array_equal(a.position[:, :2], b.position[:, :2])
        np.testing.assert_array_equal(a.velocity, b.velocity)
        np.testing.assert_array_equal(a.yaw, b.yaw)
        assert_allclose(b.position[:, 2], a.position[:, 2] + 0.3, rtol=0, atol=1e-15)


@pytest.mark.parametrize("make", [stairs_up_and_down, ramp_plan])
def test_swings_between_heights_land_on_their_footsteps_at_rest(make):
    plan = make()
    feet = swing_trajectories(plan)
    for step in plan.steps:
        foot = feet[step.side]
        for t in (step.liftoff_time, step.touchdown_time):
            sample = foot.evaluate(t)
            assert_allclose(sample.velocity, 0.0, atol=1e-15)
            assert_allclose([sample.yaw_rate, sample.roll_rate, sample.pitch_rate], 0.0,
                            atol=1e-15)
        landed = foot.evaluate(step.touchdown_time)
        assert_allclose(landed.position[0], step.position, atol=1e-15)
        assert_allclose([landed.roll[0], landed.pitch[0], landed.yaw[0]],
                        [step.roll, step.pitch, step.yaw], atol=1e-15)


def test_apex_is_above_the_higher_sole_by_the_step_height():
    plan = stairs_up_and_down()
    foot = SwingFootTrajectory(plan, Side.LEFT, step_height=0.07)
    z_before = plan.initial_left_surface[0]
    for step in (s for s in plan.steps if s.side == Side.LEFT):
        t = np.linspace(step.liftoff_time, step.touchdown_time, 2001)
        z = foot.evaluate(t).position[:, 2]
        assert z.max() == pytest.approx(max(z_before, step.z) + 0.07, abs=1e-9)
        z_before = step.z


@pytest.mark.parametrize("make", [stairs_up_and_down, ramp_plan])
def test_swing_velocity_is_the_derivative_of_the_pose(make):
    plan = make()
    h = 1e-6
    for side in Side:
        foot = SwingFootTrajectory(plan, side)
        t = np.linspace(0.0, plan.duration, 4001)
        lo, mid, hi = foot.evaluate(t - h), foot.evaluate(t), foot.evaluate(t + h)
        assert_allclose((hi.position - lo.position) / (2 * h), mid.velocity, atol=1e-5)
        for angle in ("yaw", "roll", "pitch"):
            assert_allclose((getattr(hi, angle) - getattr(lo, angle)) / (2 * h),
                            getattr(mid, f"{angle}_rate"), atol=1e-5)
        # C1 across the joins of rise, plateau, window and descent: no velocity jump.
        if foot.flat:
            continue
        for j, (_, _, tau_a, tau_b, _) in enumerate(foot._shape):
            start, duration = foot._liftoff[j], foot._touchdown[j] - foot._liftoff[j]
            joins = start + duration * np.array([0.4, 0.6, tau_a, tau_b])
            jump = foot.evaluate(joins + 1e-10).velocity - foot.evaluate(
                joins - 1e-10).velocity
            assert np.abs(jump).max() < 1e-7  # |acceleration| 2e-10 s at most


def test_tilted_soles_pose_and_angular_velocity():
    plan = ramp_plan()
    step = plan.steps[2]
    foot = SwingFootTrajectory(plan, step.side, sole_length=SOLE_LENGTH,
                               sole_width=SOLE_WIDTH)
    R, p = foot.pose(step.touchdown_time)
    assert_allclose(R[:, 2], np.array([-SLOPE, 0.0, 1.0]) / np.hypot(SLOPE, 1.0),
                    atol=1e-12)  # the sole lies on the ramp
    assert_allclose(p, step.position, atol=1e-15)
    t, h = 0.5 * (step.liftoff_time + step.touchdown_time), 1e-6
    R_dot = (foot.pose(t + h)[0] - foot.pose(t - h)[0]) / (2 * h)
    W = R_dot @ foot.pose(t)[0].T  # skew(omega)
    V = foot.spatial_velocity(t)
    assert_allclose(V[:3], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-7)
    assert np.abs(V[:2]).max() > 1e-3  # it does roll or pitch on the way
    state = foot.state_at(t)
    assert_allclose(rotation_rpy(state.roll, state.pitch, state.yaw), foot.pose(t)[0],
                    atol=1e-15)


def _bundled_terrain_plan(name):
    """A bundled terrain scenario's placed plan (glides, widened windows, tilts)."""
    from drake_walk.common.paths import scenarios_dir
    from drake_walk.config.scenario import load_scenario
    from drake_walk.planning.gait_plan import make_footstep_plan
    return make_footstep_plan(load_scenario(scenarios_dir() / name))


@pytest.mark.parametrize("make", [
    stairs_up_and_down, ramp_plan,
    *(lambda name=name: _bundled_terrain_plan(name)
      for name in ("ramp.yaml", "sideways_ramp.yaml", "stairs.yaml", "step.yaml"))])
def test_scalar_state_with_heights_equals_the_vectorised_one(make):
    """state_at's float path on terrain is evaluate's, to the bit."""
    plan = make()
    for side in Side:
        trajectory = SwingFootTrajectory(plan, side, sole_length=SOLE_LENGTH,
                                         sole_width=SOLE_WIDTH)
        for t in np.linspace(-0.2, plan.duration + 0.2, 1201):
            state, sample = trajectory.state_at(t), trajectory.evaluate(t)
            assert np.array_equal(state.position, sample.position[0])
            assert np.array_equal(state.velocity, sample.velocity[0])
            assert (state.yaw, state.roll, state.pitch) == (
                sample.yaw[0], sample.roll[0], sample.pitch[0])
            assert (state.yaw_rate, state.roll_rate, state.pitch_rate) == (
                sample.yaw_rate[0], sample.roll_rate[0], sample.pitch_rate[0])


def test_swing_clears_the_stair_edges_by_the_margin():
    plan = stairs_up_and_down()
    feet = swing_trajectories(plan).values()
    result = swing_clearance(feet, stairs_height, SOLE_LENGTH, SOLE_WIDTH)
    assert result.clears(EDGE_CLEARANCE)
    # The margin is met, not far exceeded: the check measures the edges.
    assert EDGE_CLEARANCE <= result.edge_clearance < EDGE_CLEARANCE + 0.01
    assert result.penetration > -1e-9


def test_clearance_check_catches_a_swing_that_hits_an_edge():
    plan = stairs_up_and_down()
    naive = [StraightLineSwing(plan, side) for side in Side]
    result = swing_clearance(naive, stairs_height, SOLE_LENGTH, SOLE_WIDTH)
    assert not result.clears(EDGE_CLEARANCE)
    assert result.edge_clearance < 0  # into the riser
    # Where: at a riser (x = FIRST_RISER + k RUN) within the sole's half length.
    risers = FIRST_RISER + RUN * np.arange(3)
    assert np.abs(result.point[0] - risers).min() <= SOLE_LENGTH / 2 + 1e-9


def test_clearance_check_sees_an_obstacle_on_flat_ground():
    """A 4 cm bar across the path between flat footsteps: a 5 cm swing (rising while
    it moves) grazes it; a 15 cm swing clears it."""
    plan = footstep_plan_from_list(GAIT, [(0, 0.5, A, 0.0), (1, 0.5, -A, 0.0)])

    def bar(x, y):  # between the footprints at x = 0 and 0.5
        return np.where(np.abs(np.asarray(x) - 0.25) < 0.01, 0.04, 0.0)

    low = swing_clearance(swing_trajectories(plan, 0.05).values(), bar, SOLE_LENGTH,
                          SOLE_WIDTH)
    assert not low.clears() and 0.0 <= low.edge_clearance < 0.01
    assert abs(low.point[0] - 0.25) <= 0.01 + 1e-9  # on the bar
    high = swing_clearance(swing_trajectories(plan, 0.15).values(), bar, SOLE_LENGTH,
                           SOLE_WIDTH)
    assert high.clears() and high.edge_clearance < 0.15 - 0.04
    # Flat ground: nothing to clear, and the sole never goes below it.
    flat = swing_clearance(swing_trajectories(plan).values(), lambda x, y: 0.0 * x,
                           SOLE_LENGTH, SOLE_WIDTH)
    assert flat.clears() and flat.edge_clearance == np.inf


def test_ramp_swing_stays_above_the_ramp():
    plan = ramp_plan()
    feet = [SwingFootTrajectory(plan, side, sole_length=SOLE_LENGTH,
                                sole_width=SOLE_WIDTH) for side in Side]
    result = swing_clearance(feet, lambda x, y: SLOPE * np.asarray(x), SOLE_LENGTH,
                             SOLE_WIDTH)
    assert result.clears() and result.penetration > -1e-9


def test_swing_between_heights_needs_room_for_the_margin():
    plan = stairs_up_and_down()
    with pytest.raises(InputError, match="edge_clearance"):
        SwingFootTrajectory(plan, Side.LEFT, step_height=0.02)
    SwingFootTrajectory(straight_walk(GAIT, 2), Side.LEFT, step_height=0.0)  # flat: fine
