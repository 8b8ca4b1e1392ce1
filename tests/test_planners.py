"""One system at a time: the planners of Fig. 4 (ZMP, CoM, swing foot) as Drake systems.

The planners are time-driven sources over a precomputed plan, so each test evaluates
their output ports in a context set to a few times and compares with the plan's own
functions (the pure math is tested in test_com_plan.py and test_swing.py). Tolerances
are exact up to round-off: the systems evaluate the same closed forms.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import PortDataType

from drake_walk.runs.plan import sample_plan
from drake_walk.builders.plan_diagram import build_planning_diagram
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.gait.footsteps import Side
from drake_walk.config.scenario import Scenario
from drake_walk.systems.com_planner import ComPlanner
from drake_walk.systems.footstep_zmp_planner import FootstepZmpPlanner
from drake_walk.systems.swing_foot_planner import SwingFootPlanner

STEPS = 4


@pytest.fixture(scope="module")
def straight():
    scenario = Scenario()
    footsteps, plan = make_gait_plan(scenario, STEPS)
    return scenario, footsteps, plan


@pytest.fixture(scope="module")
def turning():
    scenario = Scenario()
    scenario.walk.yaw_per_step = 0.2  # yaw changes too, so poses test the rotation
    footsteps, plan = make_gait_plan(scenario, STEPS)
    return scenario, footsteps, plan


def _sample_times(plan):
    """Times inside every phase and at its ends, plus before/after the plan."""
    times = [0.0, plan.duration, plan.duration + 0.7]
    for phase in plan.plan.phases:
        times += [phase.t_start, 0.5 * (phase.t_start + phase.t_end),
                  phase.t_start + 0.9 * (phase.t_end - phase.t_start)]
    return sorted(times)


def _vector_ports(system):
    return {system.get_output_port(i).get_name(): system.get_output_port(i)
            for i in range(system.num_output_ports())}


def test_footstep_zmp_planner_ports(straight):
    _, _, plan = straight
    system = FootstepZmpPlanner(plan)
    assert system.num_input_ports() == 0
    ports = _vector_ports(system)
    assert sorted(ports) == ["support_phase", "zmp_desired"]
    assert ports["zmp_desired"].size() == 2
    assert ports["support_phase"].size() == 1


def test_com_planner_ports(straight):
    _, _, plan = straight
    system = ComPlanner(plan)
    assert system.num_input_ports() == 0
    ports = _vector_ports(system)
    assert sorted(ports) == ["com_acceleration_desired", "com_desired",
                             "com_velocity_desired"]
    assert all(port.size() == 3 for port in ports.values())


def test_swing_foot_planner_ports(straight):
    scenario, footsteps, _ = straight
    system = SwingFootPlanner(footsteps, scenario.walk.step_height)
    assert system.num_input_ports() == 0
    ports = _vector_ports(system)
    for side in ("left", "right"):
        pose = ports[f"{side}_sole_pose_desired"]
        assert pose.get_data_type() == PortDataType.kAbstractValued
        assert isinstance(pose.Allocate().get_value(), RigidTransform)
        velocity = ports[f"{side}_sole_velocity_desired"]
        assert velocity.get_data_type() == PortDataType.kVectorValued
        assert velocity.size() == 6
    assert ports["body_orientation_desired"].size() == 3


def test_zmp_and_com_outputs_equal_the_plan(straight):
    _, _, plan = straight
    zmp_planner, com_planner = FootstepZmpPlanner(plan), ComPlanner(plan)
    zmp_context = zmp_planner.CreateDefaultContext()
    com_context = com_planner.CreateDefaultContext()
    for t in _sample_times(plan):
        zmp_context.SetTime(t)
        com_context.SetTime(t)
        T = np.array([t])
        assert_allclose(zmp_planner.GetOutputPort("zmp_desired").Eval(zmp_context),
                        plan.zmp(T)[0], rtol=0, atol=1e-15)
        assert zmp_planner.GetOutputPort("support_phase").Eval(zmp_context)[0] == \
            plan.support_phase(T)[0]
        for name, expected in (("com_desired", plan.com),
                               ("com_velocity_desired", plan.com_velocity),
                               ("com_acceleration_desired", plan.com_acceleration)):
            assert_allclose(com_planner.GetOutputPort(name).Eval(com_context),
                            expected(T)[0], rtol=0, atol=1e-15, err_msg=f"{name} at {t}")
        # The CoM height is the rolling-sphere constant c_z (Eq. 1-3).
        assert com_planner.GetOutputPort("com_desired").Eval(com_context)[2] == \
            pytest.approx(plan.com_height)


def test_support_phase_at_known_times(straight):
    # The timeline of footsteps.py, computed here from the scenario alone: initial stand,
    # a start shift of T/2, then step j's single support of T - 2 t_d starting
    # j T later, separated by double supports of 2 t_d. The left foot swings first, so
    # the right foot (2) supports the first single support, then left (1), and so on.
    scenario, _, plan = straight
    T = scenario.gait.step_period
    t_d = scenario.gait.double_support_change_time
    t0 = scenario.walk.initial_standing_time + T / 2
    system = FootstepZmpPlanner(plan)
    context = system.CreateDefaultContext()

    def phase_at(t):
        context.SetTime(t)
        return system.GetOutputPort("support_phase").Eval(context)[0]

    assert phase_at(0.0) == 0
    assert phase_at(t0 - 0.01) == 0  # end of the start shift
    for j in range(STEPS):
        single_start = t0 + j * T
        expected = 2 if j % 2 == 0 else 1
        for t in (single_start + 0.01, single_start + (T - 2 * t_d) / 2,
                  single_start + T - 2 * t_d - 0.01):
            assert phase_at(t) == expected, f"step {j} at t = {t}"
        if j < STEPS - 1:
            assert phase_at(single_start + T - t_d) == 0  # mid double support
    assert phase_at(plan.duration - 0.01) == 0
    # In single support the desired ZMP sits at the support sole's center.
    for j, step in enumerate(plan.plan.steps):
        context.SetTime(t0 + j * T + (T - 2 * t_d) / 2)
        support = plan.plan.foot_poses(context.get_time())[step.side.other()]
        assert_allclose(system.GetOutputPort("zmp_desired").Eval(context), support[:2],
                        atol=1e-12)


def _pose_and_velocity(system, context, side):
    prefix = side.name.lower()
    pose = system.GetOutputPort(f"{prefix}_sole_pose_desired").Eval(context)
    velocity = system.GetOutputPort(f"{prefix}_sole_velocity_desired").Eval(context)
    # Copies: Eval returns references into the context's cache, which the next SetTime
    # and Eval overwrite.
    return RigidTransform(pose), np.array(velocity)


def _assert_pose(pose: RigidTransform, x, y, z, yaw, what):
    assert_allclose(pose.translation(), [x, y, z], atol=1e-12, err_msg=what)
    expected = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0],
                         [0, 0, 1]])  # flat sole, heading yaw about world z
    assert_allclose(pose.rotation().matrix(), expected, atol=1e-12, err_msg=what)


def test_swing_foot_pose_at_liftoff_and_touchdown_equals_the_footsteps(turning):
    scenario, footsteps, _ = turning
    system = SwingFootPlanner(footsteps, scenario.walk.step_height)
    context = system.CreateDefaultContext()
    previous = {Side.LEFT: footsteps.initial_left, Side.RIGHT: footsteps.initial_right}
    assert any(step.yaw != 0 for step in footsteps.steps)
    for j, step in enumerate(footsteps.steps):
        other = step.side.other()
        # Liftoff: the swing foot is still on the footprint it leaves, at rest.
        context.SetTime(step.liftoff_time)
        pose, velocity = _pose_and_velocity(system, context, step.side)
        _assert_pose(pose, *previous[step.side][:2], 0.0, previous[step.side][2],
                     f"step {j} at liftoff")
        assert_allclose(velocity, np.zeros(6), atol=1e-12)
        # Mid-swing: the apex, step_height above the ground.
        context.SetTime(0.5 * (step.liftoff_time + step.touchdown_time))
        pose, _ = _pose_and_velocity(system, context, step.side)
        assert pose.translation()[2] == pytest.approx(scenario.walk.step_height)
        # Touchdown: on the planned landing, flat, at rest.
        context.SetTime(step.touchdown_time)
        pose, velocity = _pose_and_velocity(system, context, step.side)
        _assert_pose(pose, step.x, step.y, 0.0, step.yaw, f"step {j} at touchdown")
        assert_allclose(velocity, np.zeros(6), atol=1e-12)
        # Throughout the swing the support foot stays planted.
        for t in np.linspace(step.liftoff_time, step.touchdown_time, 7):
            context.SetTime(t)
            pose, velocity = _pose_and_velocity(system, context, other)
            _assert_pose(pose, *previous[other][:2], 0.0, previous[other][2],
                         f"support foot during step {j}")
            assert_allclose(velocity, np.zeros(6), atol=0)
        # The body heading follows the feet: the mean of the soles' yaws.
        context.SetTime(step.touchdown_time)
        heading = system.GetOutputPort("body_orientation_desired").Eval(context)
        assert_allclose(heading, [0.0, 0.0, 0.5 * (step.yaw + previous[other][2])],
                        atol=1e-12)
        previous[step.side] = step.pose


def test_swing_foot_velocity_is_the_derivative_of_its_pose(turning):
    scenario, footsteps, _ = turning
    system = SwingFootPlanner(footsteps, scenario.walk.step_height)
    context = system.CreateDefaultContext()
    step = footsteps.steps[1]
    h = 1e-6
    for tau in (0.2, 0.5, 0.8):
        t = step.liftoff_time + tau * (step.touchdown_time - step.liftoff_time)
        context.SetTime(t + h)
        ahead, _ = _pose_and_velocity(system, context, step.side)
        context.SetTime(t - h)
        behind, _ = _pose_and_velocity(system, context, step.side)
        context.SetTime(t)
        _, velocity = _pose_and_velocity(system, context, step.side)
        # Central differences: error O(h^2 * third derivative) ~ 1e-11; round-off
        # ~1e-16 / h = 1e-10.
        v_fd = (ahead.translation() - behind.translation()) / (2 * h)
        yaw = [np.arctan2(X.rotation().matrix()[1, 0], X.rotation().matrix()[0, 0])
               for X in (ahead, behind)]
        assert_allclose(velocity[3:], v_fd, atol=1e-7)
        assert_allclose(velocity[:3], [0, 0, (yaw[0] - yaw[1]) / (2 * h)], atol=1e-7)


def test_planning_diagram_logs_equal_sample_plan():
    scenario = Scenario()
    diagram, loggers = build_planning_diagram(scenario, steps=STEPS)
    assert diagram.get_name() == "gait_planning"
    assert sorted(loggers) == ["com_desired", "support_phase", "zmp_desired"]
    _, plan = make_gait_plan(scenario, STEPS)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(plan.duration)
    root = simulator.get_context()
    arrays = sample_plan(scenario, STEPS, periodic=False, dt=scenario.log_period)
    for name in ("zmp_desired", "com_desired"):
        log = loggers[name].FindLog(root)
        # The periodic logger samples at k * log_period, as np.arange does.
        assert_allclose(log.sample_times(), arrays["t"], rtol=0, atol=1e-12)
        assert_allclose(log.data().T, arrays[name], rtol=0, atol=1e-14, err_msg=name)
    phases = loggers["support_phase"].FindLog(root)
    assert_allclose(phases.data()[0], plan.support_phase(phases.sample_times()))
    assert set(np.unique(phases.data()[0])) == {0.0, 1.0, 2.0}


def test_com_planners_carry_the_planned_height_on_stairs():
    """ComPlanner outputs c_z, cdot_z, cddot_z of a plan with heights; the ZMP port
    stays (x, y) and the height is the plan's zmp_height."""
    from drake_walk.gait.com_plan import plan_zmp_and_com
    from drake_walk.gait.footsteps import footstep_plan_from_list
    from drake_walk.gait.parameters import GaitParameters

    gait = GaitParameters()
    A = gait.half_step_width
    rows = [(side, x, A if side == 0 else -A, 0.0, z)
            for x, z in ((0.2, 0.0), (0.45, 0.12), (0.7, 0.24)) for side in (0, 1)]
    plan = plan_zmp_and_com(footstep_plan_from_list(gait, rows), gait)
    period = 0.005
    reference = ComPlanner(plan)
    zmp = FootstepZmpPlanner(plan)
    contexts = [s.CreateDefaultContext() for s in (reference, zmp)]
    for t in period * np.arange(0, int(plan.duration / period) + 1, 37):
        for context in contexts:
            context.SetTime(t)
        T = np.array([t])
        for name, expected in (("com_desired", plan.com),
                               ("com_velocity_desired", plan.com_velocity),
                               ("com_acceleration_desired", plan.com_acceleration)):
            assert_allclose(reference.GetOutputPort(name).Eval(contexts[0]),
                            expected(T)[0], rtol=0, atol=1e-15, err_msg=name)
        assert_allclose(zmp.GetOutputPort("zmp_desired").Eval(contexts[1]), plan.zmp(T)[0],
                        rtol=0, atol=1e-15)
    assert plan.com(plan.duration)[0, 2] == pytest.approx(gait.com_height + 0.24)
