"""The multibody ZMP of a plan and its exact compensation in the closed-form CoM plan."""

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces

from drake_walk.planning.multibody_plan import (
    compensated_plan,
    multibody_zmp_of_plan,
    phase_boundaries,
    planned_motion,
)
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.gait import (
    GaitParameters,
    plan_zmp_and_com,
    plan_with_zmp_offset,
    straight_walk,
    turning_walk,
)
from drake_walk.kinematics import (
    MomentumSamples,
    error_statistics,
    multibody_zmp_of_states,
    piecewise_gradient,
    zmp_from_momentum,
)
from drake_walk.robots import make_robot_plant
from drake_walk.config.scenario import Scenario, load_scenario
from humanoid_model import make_humanoid_plant, nominal_posture


@pytest.fixture(scope="module")
def humanoid():
    plant, model = make_humanoid_plant()
    return plant, model, nominal_posture(model)


def _sphere_samples(plan, t, mass=67.68):
    """Momenta of a rolling sphere on the plan: all mass at the CoM, L_O = c x P."""
    com = plan.com(t)
    linear = mass * plan.com_velocity(t)
    return MomentumSamples(t, com, linear, np.cross(com, linear), mass)


def test_the_zmp_of_a_rolling_sphere_on_the_plan_is_the_plan_zmp():
    footsteps = straight_walk(GaitParameters(), 4)
    plan = plan_zmp_and_com(footsteps, GaitParameters())
    t = np.arange(0.0, plan.duration, 0.005)
    samples = _sphere_samples(plan, t)
    zmp = zmp_from_momentum(samples, phase_boundaries(footsteps))
    # Only the finite differences of P err (O(dt^2) inside a phase, O(dt) at its ends).
    assert np.abs(zmp - plan.zmp(t)).max() < 2e-4
    # Differencing across the single/double support boundaries smears the ZMP steps.
    smeared = zmp_from_momentum(samples)
    assert np.abs(smeared - plan.zmp(t)).max() > 0.02


def test_piecewise_gradient_does_not_cross_breaks():
    t = np.linspace(0.0, 2.0, 201)
    kinked = np.where(t < 1.0, t, 1.0 + 3.0 * (t - 1.0))[:, None]
    slope = piecewise_gradient(kinked, t, breaks=[1.0])
    assert np.allclose(slope[t < 1.0 - 1e-9], 1.0) and np.allclose(slope[t >= 1.0 - 1e-9], 3.0)


def test_at_rest_the_multibody_zmp_is_under_the_com(humanoid):
    plant, _, q0 = humanoid
    t = np.linspace(0.0, 0.1, 11)
    q = np.tile(q0, (len(t), 1))
    v = np.zeros((len(t), plant.num_velocities()))
    zmp = multibody_zmp_of_states(plant, t, q, v)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    com = plant.CalcCenterOfMassPositionInWorld(context)
    assert np.allclose(zmp, com[:2], atol=1e-12)


def _ground_wrench_zmp(plant, model, q, v, vdot):
    """Independent check: the ZMP of the ground wrench that inverse dynamics needs at
    the floating pelvis (no momentum, no finite differences)."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)  # gravity
    tau = plant.CalcInverseDynamics(context, vdot, forces)
    frame = model.body_center_frame()
    J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame,
                                          np.zeros(3), plant.world_frame(),
                                          plant.world_frame())
    base = model.floating_v_indices()
    # The generalized forces of the base are J_base^T W, W = [moment; force] at the
    # pelvis origin in world, the wrench the ground must supply.
    moment, force = np.split(np.linalg.solve(J[:, base].T, tau[base]), 2)
    o = frame.CalcPoseInWorld(context).translation()
    p_x = o[0] - (moment[1] + o[2] * force[0]) / force[2]
    p_y = o[1] + (moment[0] - o[2] * force[1]) / force[2]
    return np.array([p_x, p_y])


def test_multibody_zmp_matches_inverse_dynamics_on_a_swinging_motion(humanoid):
    """Arms and a leg swing, the pelvis sways: the momentum ZMP equals the ZMP of the
    ground wrench from inverse dynamics (analytic accelerations)."""
    plant, model, q0 = humanoid
    joints = np.concatenate([limb.v_indices for limb in (model.legs[0], *model.arms)])
    amplitude = 0.3 * np.sin(np.arange(len(joints)) + 1.0)
    base = model.floating_v_indices()[3:]  # pelvis translation (orientation kept)
    base_q = model.floating_q_indices()[4:]
    sway = np.array([0.02, 0.03, 0.01])
    w = 2 * np.pi * 1.3

    def state(t):
        q, v, vdot = q0.copy(), np.zeros(plant.num_velocities()), np.zeros(
            plant.num_velocities())
        q[joints + 1] += amplitude * np.sin(w * t)  # joint q index = v index + 1
        v[joints] = amplitude * w * np.cos(w * t)
        vdot[joints] = -amplitude * w * w * np.sin(w * t)
        q[base_q] += sway * np.sin(w * t)
        v[base] = sway * w * np.cos(w * t)
        vdot[base] = -sway * w * w * np.sin(w * t)
        return q, v, vdot

    t = np.arange(0.0, 1.0, 0.001)
    states = [state(ti) for ti in t]
    q = np.array([s[0] for s in states])
    v = np.array([s[1] for s in states])
    zmp = multibody_zmp_of_states(plant, t, q, v)
    check = np.array([_ground_wrench_zmp(plant, model, *s) for s in states[::50]])
    assert np.abs(zmp[::50] - check).max() < 2e-5  # 2.7 um measured
    # The motion does move the ZMP off the CoM by centimetres (the check is not empty).
    com = np.array([plant.CalcCenterOfMassPositionInWorld(_context_at(plant, qi))
                    for qi in q[::50]])
    assert np.abs(check - com[:, :2]).max() > 0.01


def _context_at(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


# ----- the offset planner --------------------------------------------------------------


def _base_plan(steps=4, turn=0.0):
    gait = GaitParameters()
    footsteps = turning_walk(gait, steps, turn)
    return footsteps, plan_zmp_and_com(footsteps, gait)


def test_a_zero_offset_gives_the_base_plan():
    _, base = _base_plan()
    t = np.arange(0.0, base.duration, 0.005)
    plan = plan_with_zmp_offset(base, t, np.zeros((len(t), 2)))
    probe = np.random.default_rng(0).uniform(0.0, base.duration, 500)
    for name in ("zmp", "com", "com_velocity", "com_acceleration"):
        assert np.allclose(getattr(plan, name)(probe), getattr(base, name)(probe),
                           atol=1e-12), name


def test_an_offset_plan_is_continuous_at_rest_and_obeys_the_sphere_dynamics():
    _, base = _base_plan(turn=0.2)
    t = np.arange(0.0, base.duration, 0.005)
    moving = (t > 1.0) & (t < base.duration - 1.0)
    offset = 0.01 * np.column_stack([np.sin(5 * t), np.cos(7 * t)]) * moving[:, None]
    plan = plan_with_zmp_offset(base, t, offset)
    fine = np.linspace(0.0, base.duration, 100001)
    com, velocity = plan.com(fine), plan.com_velocity(fine)
    step = fine[1] - fine[0]
    assert np.abs(np.diff(com, axis=0)).max() < 0.5 * step  # no jump (|cdot| < 0.5 m/s)
    assert np.abs(np.diff(velocity, axis=0)).max() < 10 * step  # |cddot| < 10 m/s^2
    # cddot = w^2 (c - sphere ZMP) and the sphere ZMP is the desired one plus the offset.
    accel = np.gradient(velocity[:, :2], fine, axis=0)
    sphere = plan.sphere_zmp(fine)
    assert np.percentile(np.abs(accel - plan.omega ** 2 * (com[:, :2] - sphere)),
                         99) < 1e-4
    assert np.allclose(sphere - plan.zmp(fine),
                       np.column_stack([np.interp(fine, t, offset[:, i]) for i in (0, 1)]),
                       atol=1e-12)
    # Starts and stops at rest over the feet midpoints, like the base plan.
    for end in (0.0, base.duration):
        assert np.allclose(plan.com(end), base.com(end), atol=1e-12)
        assert np.allclose(plan.com_velocity(end), 0.0, atol=1e-12)
    # In single support the desired ZMP is still the support sole center.
    single = base.support_phase(fine) != 0
    assert np.allclose(plan.zmp(fine)[single], base.zmp(fine)[single], atol=1e-12)
    # The scalar per-tick path agrees with the arrays.
    s = plan.sample(4.123)
    assert np.allclose(s.zmp, plan.zmp(4.123)[0]) and np.allclose(s.com, plan.com(4.123)[0])


def test_the_offset_planner_is_linear_in_the_offset():
    _, base = _base_plan()
    t = np.arange(0.0, base.duration, 0.01)
    rng = np.random.default_rng(3)
    a, b = 0.01 * rng.standard_normal((2, len(t), 2))
    probe = rng.uniform(0.0, base.duration, 300)
    d = {key: plan_with_zmp_offset(base, t, off).com(probe) - base.com(probe)
         for key, off in (("a", a), ("b", b), ("ab", a + b))}
    assert np.allclose(d["ab"], d["a"] + d["b"], atol=1e-12)


# ----- the multibody ZMP of a plan and its compensation ---------------------------------


@pytest.fixture(scope="module")
def short_walk(humanoid):
    scenario = Scenario()
    scenario.walk.steps = 3
    scenario.walk.initial_standing_time = scenario.walk.final_standing_time = 0.3
    footsteps, plan = make_gait_plan(scenario)
    return scenario, footsteps, plan


def test_compensation_puts_the_multibody_zmp_on_the_desired_zmp(humanoid, short_walk):
    _, model, _ = humanoid
    scenario, footsteps, base = short_walk
    result = compensated_plan(scenario, footsteps, base, model=model, max_passes=3)
    before = error_statistics(result.error_before)
    after = error_statistics(result.error_after)
    # The rolling-sphere plan is off by centimetres (the swing leg's momentum) ...
    assert max(before["max"]) > 0.015
    # ... the compensated one by well under the 2 mm target: the first (near-Newton)
    # pass ~20x better, the second down to the error's floor (~0.6 mm).
    assert result.passes >= 2
    assert max(after["max"]) < 2e-3
    assert result.max_errors[1] < 0.1 * result.max_errors[0]
    assert result.max_errors[2] < result.max_errors[1]
    # The CoM plan moves by millimetres, not more, and still starts and stops at rest.
    t = result.t
    assert np.abs(result.plan.com(t) - base.com(t)).max() < 0.015
    for end in (0.0, base.duration):
        assert np.allclose(result.plan.com_velocity(end), 0.0, atol=1e-12)


def _two_step_walk(robot: str, yaw_per_step: float = 0.0):
    scenario = load_scenario(None, robot)
    scenario.walk.steps = 2
    scenario.walk.yaw_per_step = yaw_per_step
    scenario.walk.initial_standing_time = scenario.walk.final_standing_time = 0.3
    footsteps, plan = make_gait_plan(scenario)
    _, model = make_robot_plant(scenario.robot_description())
    return scenario, footsteps, plan, model


@pytest.mark.parametrize("robot", ["humanoid", "g1"])
def test_the_plain_loop_resolves_the_plan_as_the_simulator_does(robot):
    """planned_motion's loop (resolved_plan) against the Simulator of the planners, the
    controller and the KinematicResolver, on a turning 2-step walk of a compensated
    plan: the same q(t), to round-off."""
    scenario, footsteps, base, model = _two_step_walk(robot, yaw_per_step=0.15)
    t = np.arange(0.0, base.duration, 0.005)
    offset = 0.004 * np.column_stack([np.sin(3 * t), np.cos(5 * t)])
    plan = plan_with_zmp_offset(base, t, offset)
    loop = planned_motion(scenario, footsteps, plan, model=model)
    reference = planned_motion(scenario, footsteps, plan, model=model, simulator=True)
    assert np.array_equal(loop.t, reference.t)
    assert np.abs(loop.q - reference.q).max() < 1e-9  # 6e-15 rad measured
    assert np.abs(loop.v - reference.v).max() < 1e-6
    # The walk does move (the comparison is not of a robot standing still).
    assert np.abs(reference.q - reference.q[0]).max() > 0.25  # [rad], the knees bend


def _ramp_walk(robot: str, angle_degrees: float, steps: int = 8):
    """A walk onto a known ramp along x that starts under the first steps."""
    from drake_walk.config.terrain import RampConfig

    scenario = load_scenario(None, robot)
    scenario.walk.steps = steps
    scenario.walk.initial_standing_time = scenario.walk.final_standing_time = 0.3
    scenario.ground.ramps = [RampConfig(start=0.43, length=1.0,
                                        angle_degrees=angle_degrees)]
    footsteps, plan = make_gait_plan(scenario)
    _, model = make_robot_plant(scenario.robot_description())
    return scenario, footsteps, plan, model


@pytest.mark.parametrize("robot, angle", [("g1", -8.0), ("humanoid", 8.0)])
def test_the_planned_motion_follows_the_ramp(robot, angle):
    """On a known ramp the plan's multibody motion holds the CoM on the plan's rising or
    falling height and lands each sole tilted with its footprint, as the walk's resolver
    does (com_height_input, tilted sole targets): the loop and the Simulator give the
    same q(t), and the multibody ZMP error stays centimetres, not the metres of a
    flat-ground resolution whose legs straighten down the slope."""
    scenario, footsteps, plan, model = _ramp_walk(robot, angle)
    assert not plan.flat
    loop = planned_motion(scenario, footsteps, plan, model=model)
    reference = planned_motion(scenario, footsteps, plan, model=model, simulator=True)
    # The Simulator's log may lack the sample at the plan's very end (a duration that
    # is a whole number of ticks); the rest is sample for sample.
    n = len(reference.t)
    assert len(loop.t) - n in (0, 1) and np.array_equal(loop.t[:n], reference.t)
    assert np.abs(loop.q[:n] - reference.q).max() < 1e-9
    drop = plan.com(loop.t)[:, 2]
    assert abs(drop[-1] - drop[0]) > 0.03  # [m], the plan does climb or descend
    assert np.abs(loop.momentum.com[:, 2] - drop).max() < 2e-3  # [m]
    plant = model.plant
    context = plant.CreateDefaultContext()
    for step in footsteps.steps:
        k = int(np.searchsorted(loop.t, step.touchdown_time + 0.1))
        plant.SetPositions(context, loop.q[k])
        frame = model.sole_frames()[int(step.side)]
        pitch = RollPitchYaw(frame.CalcPoseInWorld(context).rotation()).pitch_angle()
        assert abs(pitch - step.pitch) < 2e-3, (step, pitch)
    t, zmp, _ = multibody_zmp_of_plan(scenario, footsteps, plan, model=model)
    assert np.abs(zmp - plan.zmp(t)).max() < 0.1  # [m]


def test_the_fast_compensation_gives_the_plain_iterations_plan():
    """compensated_plan (the loop, under-relaxed passes, no evaluation of a candidate
    that barely moves the CoM) against the plain iteration on the Simulator path
    (relaxation 1, passes until they stop shrinking the error by 0.7): the same CoM
    plan to 0.05 mm, in fewer resolver runs."""
    from drake_walk.gait.zmp_compensation import compensate_multibody_zmp

    scenario, footsteps, base, model = _two_step_walk("humanoid")
    fast = compensated_plan(scenario, footsteps, base, model=model)

    def simulated_error(candidate):
        t, zmp, _ = multibody_zmp_of_plan(scenario, footsteps, candidate, model=model,
                                          simulator=True)
        return t, zmp - candidate.zmp(t)

    plain = compensate_multibody_zmp(base, simulated_error, max_passes=4,
                                     relaxation=1.0, com_tolerance=0.0)
    t = plain.t
    assert np.allclose(fast.error_before, plain.error_before, atol=1e-9)
    assert np.abs(fast.plan.com(t) - plain.plan.com(t)).max() < 5e-5  # 0.03 mm measured
    assert np.abs(fast.plan.com(t) - base.com(t)).max() > 2e-3  # it did compensate
    assert max(np.abs(fast.error_after).max(axis=0)) < 2e-3
    assert len(fast.max_errors) < len(plain.max_errors)  # fewer resolver runs
    assert fast.stop_reason == "com_tolerance" and fast.com_steps[-1] < 5e-5


@pytest.mark.slow
def test_multibody_zmp_of_the_true_state_matches_the_contact_force_zmp():
    """Independent check on a simulated walk: the momentum ZMP of the plant's true state
    and the ZMP of the sole contact forces (ZmpEstimator) agree to a few millimetres
    once both are averaged over 50 ms (contact impacts are not resolved at 10 ms)."""
    from drake_walk.builders.simulation import simulate
    from drake_walk.builders.walk import build_walk_diagram
    from drake_walk.builders.fall_monitor import fall_monitor

    scenario = Scenario()
    scenario.walk.steps = 3
    walk = build_walk_diagram(scenario)
    run = simulate(walk.diagram, walk.plant, walk.initial_q, walk.duration, scenario,
                   walk.loggers, monitor=fall_monitor(walk))
    plant, _ = make_humanoid_plant()
    nq = plant.num_positions()
    state = run.signals["plant_state"]
    zmp = multibody_zmp_of_states(plant, run.times, state[:, :nq], state[:, nq:])
    contact = run.signals["zmp_measured"]
    kernel = np.ones(5) / 5

    def smooth(x):
        return np.column_stack([np.convolve(x[:, i], kernel, mode="same") for i in (0, 1)])

    inside = (run.times > 0.1) & (run.times < run.times[-1] - 0.1)
    difference = (smooth(zmp) - smooth(contact))[inside]
    signal = (contact - run.signals["zmp_desired"])[inside]
    rms = np.sqrt(np.mean(difference ** 2, axis=0))
    assert rms.max() < 3e-3
    assert np.sqrt(np.mean(signal ** 2, axis=0)).min() > 3 * rms.max()


# ----- the scenario option and drake-walk plan -----------------------------------------


def test_the_planner_section_is_off_by_default_and_loads_from_yaml(tmp_path):
    from drake_walk.common.errors import InputError
    from drake_walk.config.scenario import load_scenario

    assert Scenario().planner.multibody_compensation is False
    path = tmp_path / "compensated.yaml"
    path.write_text("planner:\n  multibody_compensation: true\n  compensation_passes: 2\n")
    scenario = load_scenario(path)
    assert scenario.planner.multibody_compensation is True
    assert scenario.planner.compensation_passes == 2
    path.write_text("planner:\n  compensation_passes: -1\n")
    with pytest.raises(InputError, match="planner.compensation_passes"):
        load_scenario(path)
    path.write_text("planner:\n  multibody_compensaton: true\n")
    with pytest.raises(InputError, match="multibody_compensaton"):
        load_scenario(path)


def test_drake_walk_plan_reports_and_writes_the_multibody_zmp_error(tmp_path, capsys):
    import json

    from drake_walk.cli import main

    scenario = tmp_path / "compensated.yaml"
    scenario.write_text("planner:\n  multibody_compensation: true\n")
    out = tmp_path / "plan"
    assert main(["plan", "--scenario", str(scenario), "--steps", "2",
                 "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "multibody ZMP error (x, y) before compensation" in printed
    assert "the plan written is compensated" in printed
    summary = json.loads((out / "multibody_zmp.json").read_text())
    assert max(summary["error_before_m"]["max"]) > 0.01
    assert max(summary["error_after_m"]["max"]) < 2e-3
    assert summary["compensated"] and summary["passes"] >= 2
    arrays = np.load(out / "plan.npz")
    # The CoM written obeys the sphere ZMP; the desired ZMP is the whole-body one.
    realised = (arrays["com_desired"][:, :2]
                - arrays["com_acceleration_desired"][:, :2] / arrays["omega_n"] ** 2)
    assert np.abs(arrays["zmp_sphere"] - realised).max() < 1e-9
    assert np.abs(arrays["zmp_sphere"] - arrays["zmp_desired"]).max() > 5e-3
    assert (out / "multibody_zmp_error.png").stat().st_size > 0
    # Without the option (and without --multibody-zmp) the plan is the plain one.
    plain = tmp_path / "plain"
    assert main(["plan", "--steps", "2", "--out", str(plain)]) == 0
    assert not (plain / "multibody_zmp.json").exists()
    assert "zmp_sphere" not in np.load(plain / "plan.npz").files


@pytest.mark.slow
def test_a_walk_with_the_compensated_plan_completes(tmp_path):
    """planner.multibody_compensation reaches the walking diagram: its planners replay
    the compensated plan, and a 3-step walk on it lands every step."""
    from drake_walk.builders.walk import build_walk_diagram
    from drake_walk.runs.walk import run_walk
    from drake_walk.gait import CompensatedPlan

    scenario = Scenario()
    scenario.walk.steps = 3
    scenario.planner.multibody_compensation = True
    assert isinstance(build_walk_diagram(scenario).plan, CompensatedPlan)
    metrics = run_walk(scenario, tmp_path / "walk", replay=False)
    assert not metrics["fell"] and metrics["steps_completed"] == 3
