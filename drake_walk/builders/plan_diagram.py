"""The planners alone, with loggers: the diagram that replays a gait plan."""

from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.config.scenario import Scenario
from drake_walk.systems import ComPlanner, FootstepZmpPlanner, SwingFootPlanner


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


