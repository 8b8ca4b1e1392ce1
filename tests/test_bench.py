"""`drake-walk bench --quick` runs and writes what the issue asks; correctness, not speed.

Nothing here asserts a timing or a ratio against its target: CI machines differ. The
figures must exist, be finite and positive, and the planners' and resolvers' errors must
be small.
"""

import dataclasses
import json
import math

import numpy as np
import pytest
from humanoid_model import make_humanoid_plant, nominal_posture
from numpy.testing import assert_allclose

from drake_walk.studies.bench.planning import drake_zmp_trajectory
from drake_walk.studies.bench.resolution import (
    DifferentialIkTick,
    EmbeddedMotionTick,
    StackedLeastSquaresTick,
    TaskReferee,
    make_ticks,
)
from drake_walk.studies.bench.run import HEADLINE_KEYS, QUICK, run_bench
from drake_walk.studies.bench.simulation import run_simulation
from drake_walk.common.errors import InputError
from drake_walk.robots import load_robot_description, make_robot_plant
from drake_walk.robots import nominal_posture as robot_nominal_posture
from drake_walk.gait.com_plan import plan_zmp_and_com
from drake_walk.gait.footsteps import straight_walk
from drake_walk.gait.parameters import GaitParameters
from drake_walk.kinematics.com_jacobian import (
    MAX_DAMPING,
    SINGULAR_VALUE_THRESHOLD,
    JointVelocity,
    LimbVelocity,
    body_kinematics,
    damped_solve,
    resolve,
)

TIMING_KEYS = ("resolver_us_per_tick", "stacked_us_per_tick", "diffik_us_per_tick",
               "plant_only_real_time_factor", "planner_speedup_vs_drake_zmp_planner",
               "plant_replay_real_time_factor")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "out"
    result = run_bench(True, out)
    return out, result


def test_quick_bench_writes_json_and_markdown(quick_run):
    out, result = quick_run
    written = json.loads((out / "bench.json").read_text())
    assert written == result
    markdown = (out / "bench.md").read_text()
    assert "| figure | ours | alternative | ratio | target | met? |" in markdown
    assert written["command"] == f"drake-walk bench --quick --out {out}"
    assert written["quick"] is True
    assert written["drake_version"]
    assert written["machine"]["cpu_model"]
    assert written["machine"]["logical_cores"] >= 1


def test_headline_figures_exist_and_are_finite_and_positive(quick_run):
    _, result = quick_run
    for key in HEADLINE_KEYS:
        assert key in result, key
    for key in TIMING_KEYS:
        assert math.isfinite(result[key]) and result[key] > 0, key
    walking = result["walking_real_time_factor"]
    if walking is None:  # the dance diagram stood in; the bench says why
        assert result["simulation"]["note"]
    else:
        assert math.isfinite(walking) and walking > 0


def test_planning_errors(quick_run):
    """Ours realises its ZMP to round-off; Drake's LQR (R = 0.1) trades it for effort;
    both CoM paths are close (the LQR tracks the same ZMP)."""
    _, result = quick_run
    assert result["planner_realisation_error_m"] < 1e-9
    # Central differences (h = 1 ms) do not trust the planner's own acceleration.
    assert result["planner_realisation_error_fd_check_m"] < 1e-6
    assert 0 < result["drake_zmp_planner_realisation_error_m"] < 0.5
    for plan in result["planning"]["plans"].values():
        assert plan["errors"]["drake"]["desired_zmp_mismatch_m"] < 1e-12
        assert plan["errors"]["drake"]["com_path_max_distance_m"] < 0.2


def test_the_compensated_planning_cost_is_reported(quick_run):
    """The multibody compensation's row: the compensated plan's cost next to the plain plan's, with the
    ratio, its target, and a compensation that did its job."""
    out, result = quick_run
    assert result["compensated_planning_ms"] > 0
    assert result["compensated_to_plain_planning_ratio"] > 1
    figures = result["planning"]["compensated"]
    assert figures["evaluations"] >= 2 and figures["steps"] == 10
    assert max(figures["error_after_max_m"]) < 2e-3 < max(figures["error_before_max_m"])
    assert "| compensated plan (multibody ZMP), 10 steps" in (out / "bench.md").read_text()
    (row,) = [t for t in result["targets"] if t["name"].startswith("compensated")]
    assert row["bound"] == 10.0 and row["met"] in (True, False)


def test_resolution_task_errors(quick_run):
    _, result = quick_run
    for key in ("resolver_task_error_max", "stacked_task_error_max",
                "diffik_task_error_max"):
        assert result[key] < 1e-9, key
    assert result["resolution"]["diffik_failed_ticks"] == 0
    assert result["resolution"]["resolver_damped_ticks"] == 0


def test_the_plant_replay_reproduces_the_walk(quick_run):
    """The plant alone replaying the walk is the walk's plant: same base motion."""
    out, result = quick_run
    check = result["simulation"]["plant_replay_check"]
    assert check["reproduces"] is True
    assert result["plant_replay_max_base_deviation_m"] <= 1e-9
    assert check["plant_steps"] > 100
    assert "replaying the walk" in (out / "bench.md").read_text()


def test_targets_are_reported(quick_run):
    _, result = quick_run
    names = [t["name"] for t in result["targets"]]
    assert len(names) == 9  # planning 4, resolution 2, simulation 3
    for t in result["targets"]:
        assert t["met"] in (True, False, None)


def test_drake_gets_our_zmp_exactly_jumps_included():
    gait = GaitParameters()
    plan = plan_zmp_and_com(straight_walk(gait, 3), gait)
    zmp_d = drake_zmp_trajectory(plan)
    # Just after every boundary, and mid-segment: our ZMP jumps at single/double
    # support boundaries, and the Drake trajectory must jump with it.
    t = np.concatenate([plan.boundary_times + 1e-9,
                        [0.5 * (s.t_start + s.t_end) for s in plan.segments]])
    assert_allclose(zmp_d.vector_values(t).T, plan.zmp(t), atol=1e-12)
    jumps = np.abs(plan.zmp(plan.boundary_times + 1e-9)
                   - plan.zmp(plan.boundary_times - 1e-9)).max()
    assert jumps > 1e-3  # the plan has jumps, so the check above means something


def test_the_three_resolutions_agree_on_every_task():
    _, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid)
    referee = TaskReferee(humanoid)
    methods = (EmbeddedMotionTick(humanoid), StackedLeastSquaresTick(humanoid),
               DifferentialIkTick(humanoid, 0.005))
    for tick in make_ticks(humanoid, q0, 4, seed=1):
        velocities = [method(tick) for method in methods]
        for v in velocities:
            assert max(referee.errors(tick, v).values()) < 1e-9
        # The stacked task is square and full rank: one answer.
        assert_allclose(velocities[0], velocities[1], atol=1e-9)
        assert_allclose(velocities[0], velocities[2], atol=1e-9)


@pytest.mark.parametrize("name", ["g1", "talos", "jvrc1"])
def test_the_three_resolutions_agree_on_every_robot(name):
    """drake-walk bench --robot: the stacked task holds the joints of no limb still, as
    the resolver does, so it stays square on robots with a waist or a neck."""
    description = load_robot_description(name)
    _, robot = make_robot_plant(description)
    q0 = robot_nominal_posture(robot, description.gait.com_height,
                               description.gait.half_step_width)
    stacked = StackedLeastSquaresTick(robot)
    assert stacked.rows == robot.plant.num_velocities()
    referee = TaskReferee(robot)
    methods = (EmbeddedMotionTick(robot), stacked, DifferentialIkTick(robot, 0.005))
    for tick in make_ticks(robot, q0, 2, seed=1):
        velocities = [method(tick) for method in methods]
        for v in velocities:
            assert max(referee.errors(tick, v).values()) < 1e-9
        assert_allclose(velocities[0], velocities[1], atol=1e-9)
        assert_allclose(velocities[0], velocities[2], atol=1e-9)
        assert_allclose(velocities[0][robot.held_v_indices()], 0.0, atol=1e-12)


def test_a_walking_diagram_that_does_not_build_gives_way_to_the_dance(monkeypatch):
    import drake_walk.studies.bench.simulation

    def broken(*args, **kwargs):
        raise RuntimeError("under construction")

    monkeypatch.setattr(drake_walk.studies.bench.simulation, "build_walk_diagram", broken)
    settings = dataclasses.replace(QUICK, sim_duration=0.05, sim_repeats=1,
                                   sim_profile_duration=0.02)
    result = run_simulation(settings)
    assert result["headline"]["walking_real_time_factor"] is None
    assert result["headline"]["plant_only_real_time_factor"] > 0
    assert result["details"]["controlled_diagram"] == "dance"
    assert "under construction" in result["details"]["note"]
    assert all(t["met"] is None for t in result["targets"])


def test_bad_input_is_an_input_error(tmp_path):
    a_file = tmp_path / "file"
    a_file.write_text("not a folder")
    with pytest.raises(InputError, match="existing file"):
        run_bench(True, a_file)
    with pytest.raises(InputError, match="quick"):
        run_bench("yes", tmp_path / "out")
    assert not (tmp_path / "out").exists()


# ----- the com_jacobian speed-ups that the resolution bench measures ---------------------


def test_kinematics_without_arm_jacobians_resolve_the_same():
    """Joint-space arms need no end-point Jacobian; skipping them changes nothing."""
    plant, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid)
    context = plant.CreateDefaultContext()
    for tick in make_ticks(humanoid, q0, 2, seed=2):
        plant.SetPositions(context, tick.q)
        full = body_kinematics(humanoid, context)
        legs = body_kinematics(humanoid, context, ("left_leg", "right_leg"))
        assert legs.limbs["left_arm"].jacobian is None
        motions = {tick.swing: LimbVelocity(tick.swing_velocity),
                   "left_arm": JointVelocity(tick.arm_qdot[:6]),
                   "right_arm": JointVelocity(tick.arm_qdot[6:])}
        a = resolve(full, tick.base, tick.com_velocity, tick.body_angular_velocity,
                    motions)
        b = resolve(legs, tick.base, tick.com_velocity, tick.body_angular_velocity,
                    motions)
        assert_allclose(a.body_velocity, b.body_velocity, atol=0)
        for name in a.qdot:
            assert_allclose(a.qdot[name], b.qdot[name], atol=0)
        with pytest.raises(ValueError, match="no Jacobian"):
            resolve(legs, tick.base, tick.com_velocity, tick.body_angular_velocity,
                    dict(motions, left_arm=LimbVelocity(np.zeros(6))))


@pytest.mark.parametrize("smallest", [
    (0.2, 0.1),  # well conditioned: the inverse answers
    (0.2, 1.5e-3),  # just above the threshold: the inverse's bound still proves it
    (1.2e-3, 1.05e-3),  # above, but the bound cannot prove it: the SVD decides, no damping
    (0.2, 5e-4),  # below: the SVD damps
])
def test_damped_solve_fast_path_agrees_with_the_svd(smallest):
    """The inverse-based shortcut answers only when ||A^-1||_F proves s_min >= threshold;
    otherwise the SVD decides, with its damping rule."""
    rng = np.random.default_rng(7)
    U, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    V, _ = np.linalg.qr(rng.normal(size=(6, 6)))
    s = np.array([2.0, 1.0, 0.5, 0.3, *smallest])
    s_min = s.min()
    A = U @ np.diag(s) @ V.T
    b = rng.normal(size=(6, 2))
    x, damping = damped_solve(A, b)
    lam = 0.0 if s_min >= SINGULAR_VALUE_THRESHOLD else MAX_DAMPING * np.sqrt(
        1 - (s_min / SINGULAR_VALUE_THRESHOLD) ** 2)
    assert damping == pytest.approx(lam, abs=1e-15)
    expected = V @ np.diag(s / (s ** 2 + lam ** 2)) @ U.T @ b
    assert_allclose(x, expected, rtol=1e-9, atol=1e-9)
