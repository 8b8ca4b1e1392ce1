"""The fast forms of Fig. 4's blocks (drake_walk.systems.WalkBlocks(fast=True)) held to
their reference systems on the same contexts, at every control tick of a walk.

The walking diagram is built with the fast blocks and simulated; at every control tick
a monitor reads what each fast block sees in the diagram (its time, its inputs) and
evaluates the reference system on the same values in a context of its own:

- zmp_planner: exact up to round-off (1e-12 m), support phase equal;
- com_planner: CoM within 1e-9 m (the issue's bound; at the ticks, the Hermite's knots,
  it is round-off), velocity within 1e-9 m/s, acceleration within 1e-8 m/s^2; between
  the ticks the bound is checked over the whole plan by `test_com_plan_between_ticks`;
- walking_controller, zmp_desired_filter: round-off (1e-12 m/s, m);
- zmp_estimator: round-off (1e-12 m, 1e-9 N), the same NaNs;
- com_estimator: round-off (1e-12 m, 1e-12 rad), on the fast one's filtered tilt.

The short walk runs in CI; the whole default walk (10 steps) is slow.
"""

import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus

from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.gait import natural_frequency
from drake_walk.robots import make_robot_plant
from drake_walk.config.scenario import Scenario
from drake_walk.systems import (
    ComEstimator,
    ComPlanner,
    FootstepZmpPlanner,
    WalkingController,
    ZmpEstimator,
    ZmpFilter,
)
from drake_walk.systems.fast_planners import com_trajectory

FIG4_BLOCKS = ("zmp_planner", "com_planner", "swing_foot_planner", "walking_controller",
               "kinematic_resolver", "zmp_estimator", "com_estimator",
               "zmp_desired_filter", "zmp_measured_filter")


def _ports(system):
    inputs = sorted(system.get_input_port(i).get_name()
                    for i in range(system.num_input_ports()))
    outputs = sorted(system.get_output_port(i).get_name()
                     for i in range(system.num_output_ports()))
    return inputs, outputs


def test_fast_blocks_keep_the_reference_names_and_ports():
    scenario = Scenario()
    reference = build_walk_diagram(scenario, steps=2, fast_blocks=False).diagram
    fast = build_walk_diagram(scenario, steps=2, fast_blocks=True).diagram
    for name in FIG4_BLOCKS:
        assert _ports(fast.GetSubsystemByName(name)) == \
            _ports(reference.GetSubsystemByName(name)), name
    dot = fast.GetGraphvizString(max_depth=1)
    for name in FIG4_BLOCKS:
        assert name in dot, name
    # The fast planners are Drake primitives: no Python per tick.
    assert type(fast.GetSubsystemByName("zmp_planner")).__name__ == "Diagram"
    assert type(fast.GetSubsystemByName("com_planner")).__name__ == "Diagram"


class _Referee:
    """Evaluates the reference blocks on what the fast ones see, tick by tick."""

    def __init__(self, walk, scenario):
        self.walk = walk
        diagram = walk.diagram
        self.period = scenario.control_period
        self.fast = {name: diagram.GetSubsystemByName(name) for name in FIG4_BLOCKS}
        gains = scenario.controller
        _, model = make_robot_plant(scenario.robot_description())
        plant = walk.plant
        self.reference = dict(
            zmp_planner=FootstepZmpPlanner(walk.plan),
            com_planner=ComPlanner(walk.plan),
            walking_controller=WalkingController(
                gains.k_p, gains.k_c, natural_frequency(scenario.gait.com_height)),
            zmp_desired_filter=ZmpFilter(gains.zmp_filter_time_constant, self.period,
                                         walk.footsteps.initial_midpoint()[:2]),
            zmp_estimator=ZmpEstimator(
                plant, walk.robot.foot_body_names(),
                on_contact_surface=scenario.robot.zmp_on_contact_surface),
            com_estimator=ComEstimator(
                model, plant.num_positions(), plant.num_velocities(),
                sole_tilt=scenario.robot.estimates_sole_tilt,
                tilt_time_constant=scenario.robot.com_estimate_tilt_filter_time_constant,
                period=self.period, min_tilt=scenario.robot.com_estimate_min_tilt),
        )
        self.contexts = {name: system.CreateDefaultContext()
                         for name, system in self.reference.items()}
        self.errors = {}  # name -> largest difference seen
        self.ticks = 0
        self.nan_mismatches = 0

    def _note(self, name, fast, reference):
        fast, reference = np.asarray(fast, float), np.asarray(reference, float)
        both_nan = np.isnan(fast) & np.isnan(reference)
        self.nan_mismatches += int(np.sum(np.isnan(fast) != np.isnan(reference)))
        difference = np.where(both_nan, 0.0, np.abs(fast - reference))
        self.errors[name] = max(self.errors.get(name, 0.0), float(np.max(difference)))

    def _fast_inputs(self, root, name):
        system = self.fast[name]
        context = system.GetMyContextFromRoot(root)
        return {system.get_input_port(i).get_name(): system.get_input_port(i).Eval(context)
                for i in range(system.num_input_ports())}

    def _fast_outputs(self, root, name):
        system = self.fast[name]
        context = system.GetMyContextFromRoot(root)
        return {system.get_output_port(i).get_name():
                system.get_output_port(i).Eval(context)
                for i in range(system.num_output_ports())}

    def _reference_outputs(self, name, time=None, inputs=None):
        system, context = self.reference[name], self.contexts[name]
        if time is not None:
            context.SetTime(time)
        for port_name, value in (inputs or {}).items():
            port = system.GetInputPort(port_name)
            if isinstance(value, np.ndarray):
                port.FixValue(context, value)
            else:
                port.FixValue(context, AbstractValue.Make(value))
        return {system.get_output_port(i).get_name():
                system.get_output_port(i).Eval(context)
                for i in range(system.num_output_ports())}

    def _compare(self, name, fast, reference, names=None):
        for port in names or reference:
            self._note(f"{name}.{port}", fast[port], reference[port])

    def __call__(self, root):
        t = root.get_time()
        if abs(t / self.period - round(t / self.period)) > 1e-6:
            return EventStatus.Succeeded()
        self.ticks += 1
        for name in ("zmp_planner", "com_planner"):
            self._compare(name, self._fast_outputs(root, name),
                          self._reference_outputs(name, time=t))
        # The CoM estimator's filtered tilt: the reference reads the fast one's state
        # (the update is one implementation, inherited), then both outputs are compared.
        name = "com_estimator"
        fast = self.fast[name]
        if fast.num_discrete_state_groups() > 0:
            self.contexts[name].SetDiscreteState(
                fast.GetMyContextFromRoot(root).get_discrete_state().Clone())
        for name in ("walking_controller", "zmp_estimator", "com_estimator"):
            self._compare(name, self._fast_outputs(root, name),
                          self._reference_outputs(name, time=t,
                                                  inputs=self._fast_inputs(root, name)))
        # The filter's state: both hold the update of the last tick; then the
        # reference takes this tick's update from the same input.
        name = "zmp_desired_filter"
        reference = self.reference[name]
        context = self.contexts[name]
        self._compare(name, self._fast_outputs(root, name),
                      self._reference_outputs(name))
        reference.get_input_port().FixValue(
            context, self._fast_inputs(root, name)["zmp_measured"])
        context.SetDiscreteState(
            reference.EvalUniquePeriodicDiscreteUpdate(context).value())
        return EventStatus.Succeeded()


def _referee_walk(steps):
    from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
    scenario = Scenario()
    walk = build_walk_diagram(scenario, steps=steps, fast_blocks=True)
    referee = _Referee(walk, scenario)
    simulator = Simulator(walk.diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    root = simulator.get_mutable_context()
    walk.plant.SetPositions(walk.plant.GetMyMutableContextFromRoot(root), walk.initial_q)
    simulator.set_monitor(referee)
    simulator.Initialize()
    simulator.AdvanceTo(walk.duration)
    return walk, referee


TOLERANCES = {
    "zmp_planner.zmp_desired": 1e-12, "zmp_planner.support_phase": 0.0,
    "com_planner.com_desired": 1e-9, "com_planner.com_velocity_desired": 1e-9,
    "com_planner.com_acceleration_desired": 1e-8,
    "walking_controller.com_velocity_command": 1e-12,
    "zmp_desired_filter.zmp_filtered": 1e-12,
    "zmp_estimator.zmp_measured": 1e-12, "zmp_estimator.zmp_valid": 0.0,
    "zmp_estimator.left_cop": 1e-12, "zmp_estimator.right_cop": 1e-12,
    "zmp_estimator.foot_normal_forces": 1e-9,
    "com_estimator.com_measured": 1e-12, "com_estimator.base_sole_tilt": 1e-12,
}


def _check(walk, referee):
    ticks = int(round(walk.duration / referee.period))
    assert referee.ticks >= ticks  # every tick was refereed
    assert referee.nan_mismatches == 0
    assert set(referee.errors) == set(TOLERANCES)
    for name, tolerance in TOLERANCES.items():
        assert referee.errors[name] <= tolerance, (name, referee.errors[name])


def test_fast_blocks_match_the_reference_over_a_short_walk():
    walk, referee = _referee_walk(steps=1)
    _check(walk, referee)


@pytest.mark.slow
def test_fast_blocks_match_the_reference_over_the_default_walk():
    walk, referee = _referee_walk(steps=None)
    _check(walk, referee)


@pytest.mark.parametrize("yaw_per_step", [0.0, 0.2])
def test_com_plan_between_ticks(yaw_per_step):
    """The Hermite CoM plan at 2 ms spacing (between the 5 ms knots too), over a whole
    10-step plan: the CoM within 1e-9 m of the closed form (measured: ~3e-11 m)."""
    scenario = Scenario()
    scenario.walk.yaw_per_step = yaw_per_step
    _, plan = make_gait_plan(scenario)
    trajectory = com_trajectory(plan, scenario.control_period)
    times = np.arange(0.0, plan.duration, 0.002) + 0.0007
    fast = np.array([trajectory.value(t)[:, 0] for t in times])
    reference = np.hstack([plan.com(times), plan.com_velocity(times),
                           plan.com_acceleration(times)])
    error = np.abs(fast - reference)
    assert error[:, :3].max() < 1e-9
    assert error[:, 3:6].max() < 1e-8
    assert error[:, 6:].max() < 1e-7
    assert not math.isclose(error[:, :3].max(), 0.0)  # between knots: an interpolant


def test_fast_planners_on_a_plan_off_the_control_grid():
    """Boundaries off the 5 ms grid (0.373 s of standing, 0.93 s steps), evaluated at
    random times and just either side of every boundary: the ZMP (jumps included) and
    the support phase as the reference, the CoM within 1e-9 m."""
    from drake_walk.systems.fast_planners import support_trajectory, zmp_trajectory
    scenario = Scenario()
    scenario.walk.steps = 3
    scenario.walk.initial_standing_time = 0.373
    scenario.walk.final_standing_time = 0.41
    scenario.gait.step_period = 0.93
    _, plan = make_gait_plan(scenario)
    zmp, support = zmp_trajectory(plan), support_trajectory(plan)
    com = com_trajectory(plan, scenario.control_period)
    rng = np.random.default_rng(3)
    boundaries = plan.boundary_times
    times = np.sort(np.concatenate([
        rng.uniform(0.0, plan.duration, 400), boundaries, boundaries - 1e-7,
        boundaries + 1e-7, [0.0, plan.duration]]))
    assert np.abs(np.array([zmp.value(t)[:, 0] for t in times])
                  - plan.zmp(times)).max() < 1e-12
    assert np.array_equal(np.array([support.value(t)[0, 0] for t in times]),
                          plan.support_phase(times).astype(float))
    error = np.abs(np.array([com.value(t)[:, 0] for t in times]) - np.hstack(
        [plan.com(times), plan.com_velocity(times), plan.com_acceleration(times)]))
    assert error[:, :3].max() < 1e-9
    assert error[:, 3:6].max() < 1e-8
    assert error[:, 6:].max() < 1e-8  # just before a jump of the acceleration too


@pytest.mark.parametrize("feedforward_only", [False, True])
def test_fast_controller_matches_eq31_on_random_inputs(feedforward_only):
    from drake_walk.systems.fast_linear import make_fast_walking_controller
    gains = Scenario().controller
    k_p = [0.0, 0.0] if feedforward_only else gains.k_p
    k_c = [0.0, 0.0] if feedforward_only else gains.k_c
    omega = natural_frequency(Scenario().gait.com_height)
    reference = WalkingController(k_p, k_c, omega, feedforward_only=feedforward_only)
    fast = make_fast_walking_controller(k_p, k_c, omega, feedforward_only=feedforward_only)
    contexts = reference.CreateDefaultContext(), fast.CreateDefaultContext()
    rng = np.random.default_rng(7)
    for _ in range(50):
        outputs = []
        values = {reference.get_input_port(i).get_name():
                  rng.normal(size=reference.get_input_port(i).size())
                  for i in range(reference.num_input_ports())}
        for system, context in zip((reference, fast), contexts):
            for name, value in values.items():
                system.GetInputPort(name).FixValue(context, value)
            outputs.append(system.GetOutputPort("com_velocity_command").Eval(context))
        np.testing.assert_allclose(outputs[1], outputs[0], atol=1e-12)
    if feedforward_only:
        np.testing.assert_array_equal(outputs[1], values["com_velocity_desired"][:2])


def test_fast_zmp_estimator_without_contact_is_nan_like_the_reference():
    from pydrake.multibody.plant import ContactResults

    from drake_walk.systems.fast_zmp_estimator import FastZmpEstimator
    walk = build_walk_diagram(Scenario(), steps=1)
    feet = walk.robot.foot_body_names()
    outputs = []
    for system in (ZmpEstimator(walk.plant, feet), FastZmpEstimator(walk.plant, feet)):
        context = system.CreateDefaultContext()
        system.GetInputPort("contact_results").FixValue(
            context, AbstractValue.Make(ContactResults()))
        outputs.append({system.get_output_port(i).get_name():
                        np.array(system.get_output_port(i).Eval(context))
                        for i in range(system.num_output_ports())})
    reference, fast = outputs
    assert set(fast) == set(reference)
    for name in reference:
        np.testing.assert_array_equal(fast[name], reference[name], err_msg=name)
    assert np.all(np.isnan(fast["zmp_measured"])) and fast["zmp_valid"][0] == 0.0
