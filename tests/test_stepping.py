"""The controller and the robot stepped apart (drake_walk.builders.stepping) run the
same loop as the one Diagram: the same logs, sample for sample.

Why they can be equal, not just close: at a control tick Drake handles every update of
the one Diagram from the values before any of them (the plant's step, an unrestricted
update, before the discrete ones), and SteppedSimulator takes the same order: the
plant's step at t with the controller's outputs from before t, then the controller's
update from the robot's outputs after that step, then its new outputs on the robot.
"""

import copy

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem

from drake_walk.builders.dance import build_dance_diagram
from drake_walk.builders.fall_monitor import fall_monitor
from drake_walk.builders.simulation import simulate
from drake_walk.builders.steered_walk import steered_scenario
from drake_walk.builders.stepping import SteppedLoop
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.config.scenario import Scenario

# What "equal" allows: the runs are bit for bit the same today; a future Drake that
# reorders a sum may move the last digits.
TOLERANCE = 1e-9


def _both_ways(build, scenario, duration=None):
    """{stepped: SimulationRun} of the loop `build(stepped)` built both ways."""
    runs = {}
    for stepped in (False, True):
        built = build(stepped)
        assert isinstance(built.diagram, SteppedLoop) == stepped
        runs[stepped] = simulate(
            built.diagram, built.plant, built.initial_q,
            duration if duration is not None else built.duration, scenario,
            built.loggers, monitor=fall_monitor(built), setup=getattr(built, "setup", None))
    return runs[False], runs[True]


def _assert_same_logs(one, stepped):
    assert sorted(one.signals) == sorted(stepped.signals)
    np.testing.assert_array_equal(one.times, stepped.times)
    assert one.sim_time_s == stepped.sim_time_s
    for name, values in one.signals.items():
        other = stepped.signals[name]
        assert values.shape == other.shape, name
        # NaN where the other is NaN (a ZMP with no foot loaded), else within TOLERANCE.
        np.testing.assert_array_equal(np.isnan(values), np.isnan(other), err_msg=name)
        np.testing.assert_allclose(other, values, rtol=0, atol=TOLERANCE, err_msg=name)


def test_a_short_walk_stepped_apart_logs_what_the_one_diagram_logs():
    scenario = Scenario()
    one, stepped = _both_ways(
        lambda s: build_walk_diagram(scenario, steps=2, stepped=s), scenario)
    assert len(one.times) > 100
    _assert_same_logs(one, stepped)


def test_a_fall_stops_both_ways_at_the_same_time():
    scenario = Scenario()
    scenario.walk.push.force = 400.0  # a shove the walk cannot take
    scenario.walk.push.start_time = 1.0
    scenario.walk.push.duration = 0.2
    one, stepped = _both_ways(
        lambda s: build_walk_diagram(scenario, steps=4, stepped=s), scenario)
    assert one.sim_time_s < 4.0  # it fell, and the monitor ended the run
    _assert_same_logs(one, stepped)


def test_the_robot_part_runs_no_python_system():
    """The robot's part is Drake's C++ systems only: nothing in Python is asked for
    witness functions at every plant step (a push or encoder noise adds theirs)."""
    loop = build_walk_diagram(Scenario(), steps=1, stepped=True).diagram
    python = [s.get_name() for s in loop.robot.GetSystems() if isinstance(s, LeafSystem)
              and type(s).__module__.startswith("drake_walk")]
    assert python == []
    names = {s.get_name() for s in loop.controller.GetSystems()}
    assert {"zmp_planner", "com_planner", "walking_controller", "kinematic_resolver",
            "zmp_estimator", "com_estimator"} <= names


def test_the_one_diagram_reads_like_fig4():
    """A controller subdiagram and a robot subdiagram, the loggers beside them."""
    diagram = build_walk_diagram(Scenario(), steps=1).diagram
    names = [s.get_name() for s in diagram.GetSystems()]
    assert "controller" in names and "robot" in names
    others = [n for n in names if n not in ("controller", "robot")]
    assert others and all(n.endswith("_logger") or n == "zmp_desired_step_start"
                          for n in others), others
    dot = diagram.GetGraphvizString(max_depth=1)
    for port in ("servo_velocity_desired", "contact_results", "state"):
        assert port in dot


@pytest.mark.slow
def test_the_default_walk_stepped_apart_logs_what_the_one_diagram_logs():
    scenario = Scenario()
    one, stepped = _both_ways(lambda s: build_walk_diagram(scenario, stepped=s), scenario)
    _assert_same_logs(one, stepped)


@pytest.mark.slow
def test_a_commanded_walk_stepped_apart_logs_what_the_one_diagram_logs():
    scenario = steered_scenario(Scenario())
    scenario.walk.commands[0].forward *= 0.5
    one, stepped = _both_ways(lambda s: build_walk_diagram(scenario, stepped=s),
                              scenario, duration=3.0)
    _assert_same_logs(one, stepped)


@pytest.mark.slow
@pytest.mark.parametrize("compensate", [True, False])
def test_the_dance_stepped_apart_logs_what_the_one_diagram_logs(compensate):
    scenario = copy.deepcopy(Scenario())
    one, stepped = _both_ways(
        lambda s: build_dance_diagram(scenario, compensate=compensate, stepped=s),
        scenario, duration=2.0)
    _assert_same_logs(one, stepped)
