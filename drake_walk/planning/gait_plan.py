"""A scenario's gait plan: its footsteps and their exact ZMP and CoM plan (compensated
for the robot's multibody ZMP error when the scenario's planner says so)."""

from drake_walk.gait.com_plan import ZmpComPlan, plan_zmp_and_com
from drake_walk.gait.footsteps import (
    FootstepPlan,
    Side,
    footstep_plan_from_list,
    sideways_walk,
    straight_walk,
    turning_walk,
)
from drake_walk.config.scenario import Scenario


def make_footstep_plan(scenario: Scenario, steps: int | None = None) -> FootstepPlan:
    """The scenario's footstep plan; `steps` overrides the scenario's step count."""
    walk, gait = scenario.walk, scenario.gait
    first_swing = Side.LEFT if walk.first_swing == "left" else Side.RIGHT
    timing = dict(initial_standing_time=walk.initial_standing_time,
                  final_standing_time=walk.final_standing_time)
    if walk.footsteps:
        rows = [(Side.LEFT if row.side == "left" else Side.RIGHT, row.x, row.y, row.yaw)
                for row in walk.footsteps]
        return footstep_plan_from_list(gait, rows, **timing)
    count = walk.steps if steps is None else steps
    if walk.yaw_per_step != 0.0:
        return turning_walk(gait, count, walk.yaw_per_step, first_swing=first_swing,
                            **timing)
    if walk.sideways_step != 0.0:
        return sideways_walk(gait, count, walk.sideways_step, first_swing=first_swing,
                             **timing)
    return straight_walk(gait, count, first_swing=first_swing, **timing)


def make_gait_plan(scenario: Scenario, steps: int | None = None
                   ) -> tuple[FootstepPlan, ZmpComPlan]:
    """The footstep plan and its exact ZMP/CoM plan; with planner.multibody_compensation
    the CoM plan is compensated for the multibody ZMP error (a CompensatedPlan, see
    `drake_walk.planning.multibody_plan.compensated_plan`; it costs seconds, not ms)."""
    footsteps = make_footstep_plan(scenario, steps)
    plan = plan_zmp_and_com(footsteps, scenario.gait)
    if scenario.planner.multibody_compensation:
        from drake_walk.planning.multibody_plan import compensated_plan

        plan = compensated_plan(scenario, footsteps, plan).plan
    return footsteps, plan
