"""`drake-walk plan`: sample a gait plan (or the paper's periodic solution) to files."""

from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_walk.analysis.plots import plot_top_view, plot_zmp_com_against_time
from drake_walk.apps.planning import make_gait_plan
from drake_walk.errors import InputError
from drake_walk.gait.footsteps import footstep_array
from drake_walk.gait.parameters import natural_frequency
from drake_walk.gait.periodic import periodic_footsteps, periodic_reference
from drake_walk.output import atomic_output_dir
from drake_walk.robots import SoleSize
from drake_walk.scenario import Scenario
from drake_walk.systems import ComPlanner, FootstepZmpPlanner, SwingFootPlanner

MAX_SAMPLES = 10_000_000


def _check_sample_count(duration: float, dt: float) -> None:
    if duration / dt > MAX_SAMPLES:
        raise InputError(
            f"--dt {dt!r}: {duration:g} s would take {duration / dt:.3g} samples; "
            f"choose dt >= {duration / MAX_SAMPLES:.3g} s")


def sample_plan(scenario: Scenario, steps: int | None, periodic: bool, dt: float
                ) -> dict[str, np.ndarray]:
    """The arrays of plan.npz, sampled every `dt` seconds."""
    gait = scenario.gait
    omega_n = natural_frequency(gait.com_height)
    if periodic:
        periods = scenario.walk.steps if steps is None else steps
        _check_sample_count(periods * gait.step_period, dt)
        t = np.arange(0.0, periods * gait.step_period - 0.5 * dt, dt)
        sample = periodic_reference(gait, t)
        height = np.full((len(t), 1), gait.com_height)
        zeros = np.zeros((len(t), 1))
        return dict(
            t=t, zmp_desired=sample.zmp,
            com_desired=np.hstack([sample.com, height]),
            com_velocity_desired=np.hstack([sample.com_velocity, zeros]),
            com_acceleration_desired=np.hstack([sample.com_acceleration, zeros]),
            footsteps=periodic_footsteps(gait, periods), omega_n=np.float64(omega_n))
    footsteps, plan = make_gait_plan(scenario, steps)
    _check_sample_count(plan.duration, dt)
    t = np.arange(0.0, plan.duration + 0.5 * dt, dt)
    t = t[t <= plan.duration]
    return dict(
        t=t, zmp_desired=plan.zmp(t), com_desired=plan.com(t),
        com_velocity_desired=plan.com_velocity(t),
        com_acceleration_desired=plan.com_acceleration(t),
        footsteps=footstep_array(footsteps), omega_n=np.float64(omega_n))


def plan_sole_sizes(scenario: Scenario):
    """The scenario's robot's (left, right) sole rectangles, as top views draw them."""
    return tuple(SoleSize(leg.sole.length, leg.sole.width)
                 for leg in scenario.robot_description().legs)


def write_plan(scenario: Scenario, out_dir: str | Path, steps: int | None = None,
               periodic: bool = False, dt: float = 0.005) -> dict[str, np.ndarray]:
    """Writes DIR/plan.npz, plan_zmp_com.png (like Fig. 3) and plan_top_view.png."""
    arrays = sample_plan(scenario, steps, periodic, dt)
    kind = "periodic solution, Eq. (4)-(13)" if periodic else "footstep plan"
    with atomic_output_dir(out_dir) as staging:
        np.savez(staging / "plan.npz", **arrays)
        plot_zmp_com_against_time(
            staging / "plan_zmp_com.png", arrays["t"], arrays["com_desired"],
            arrays["zmp_desired"], title=f"Desired ZMP and CoM ({kind})")
        plot_top_view(
            staging / "plan_top_view.png", arrays["footsteps"], arrays["zmp_desired"],
            arrays["com_desired"], plan_sole_sizes(scenario),
            title=f"Footprints, ZMP and CoM ({kind})")
    return arrays


def build_planning_diagram(scenario: Scenario, steps: int | None = None,
                           log_period: float | None = None):
    """The planners alone, with loggers: a diagram that replays a gait plan.

    Returns (diagram, loggers) where loggers maps 'zmp_desired', 'com_desired' and
    'support_phase' to their VectorLogSinks.
    """
    footsteps, plan = make_gait_plan(scenario, steps)
    period = scenario.log_period if log_period is None else log_period
    builder = DiagramBuilder()
    zmp_planner = builder.AddNamedSystem("zmp_planner", FootstepZmpPlanner(plan))
    com_planner = builder.AddNamedSystem("com_planner", ComPlanner(plan))
    builder.AddNamedSystem(
        "swing_foot_planner", SwingFootPlanner(footsteps, scenario.walk.step_height))
    loggers = {}
    for name, port in (("zmp_desired", zmp_planner.GetOutputPort("zmp_desired")),
                       ("support_phase", zmp_planner.GetOutputPort("support_phase")),
                       ("com_desired", com_planner.GetOutputPort("com_desired"))):
        loggers[name] = LogVectorOutput(port, builder, period)
        loggers[name].set_name(f"{name}_logger")
    diagram = builder.Build()
    diagram.set_name("gait_planning")
    return diagram, loggers
