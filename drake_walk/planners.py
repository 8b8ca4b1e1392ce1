"""The planners of the paper's Fig. 4 as Drake systems: ZMP, CoM and swing foot.

Each is a stateless, time-driven LeafSystem over a precomputed `ZmpComPlan` (the exact
closed-form plan of `drake_walk.com_plan`). Not to be confused with
`pydrake.planning.ZmpPlanner`, Drake's LQR-based planner: ours is closed form.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_walk.com_plan import ZmpComPlan, plan_zmp_and_com
from drake_walk.footsteps import (
    FootstepPlan,
    Side,
    footstep_plan_from_list,
    sideways_walk,
    straight_walk,
    turning_walk,
)
from drake_walk.scenario import Scenario
from drake_walk.swing import SwingFootTrajectory


class FootstepZmpPlanner(LeafSystem):
    """The desired ZMP of a footstep plan and its support phase (paper Fig. 2, Eq. 4, 9).

    The ZMP is constant at the support sole's center in single support and moves
    linearly in double support (where it equals the CoM, as in the paper).

    .. pydrake_system::

        name: FootstepZmpPlanner
        output_ports:
        - zmp_desired      # [m], (x, y) on the ground, world frame
        - support_phase    # 0 double support, 1 left foot, 2 right foot
    """

    def __init__(self, plan: ZmpComPlan):
        super().__init__()
        self._plan = plan
        self._sample = _time_cache(self, plan.sample)
        depends = {self._sample.ticket()}
        self.DeclareVectorOutputPort(
            "zmp_desired", 2,
            lambda context, output: output.SetFromVector(self._sample.Eval(context).zmp),
            prerequisites_of_calc=depends)
        self.DeclareVectorOutputPort(
            "support_phase", 1,
            lambda context, output: output.SetFromVector(
                [float(self._sample.Eval(context).support_phase)]),
            prerequisites_of_calc=depends)


class ComPlanner(LeafSystem):
    """The desired CoM from the planned ZMP, in closed form (paper Sec. III, Eq. 5-13).

    Per plan segment c(t) = p(t) + a cosh(omega_n t) + b sinh(omega_n t); the CoM
    height is the constant c_z of the rolling-sphere model (Eq. 1-3).

    .. pydrake_system::

        name: ComPlanner
        output_ports:
        - com_desired               # [m], (x, y, z) in world
        - com_velocity_desired      # [m/s]
        - com_acceleration_desired  # [m/s^2]
    """

    def __init__(self, plan: ZmpComPlan):
        super().__init__()
        self._plan = plan
        # The three outputs at one time come from one evaluation of the plan.
        self._sample = _time_cache(self, plan.sample)
        for name, field in (("com_desired", "com"),
                            ("com_velocity_desired", "com_velocity"),
                            ("com_acceleration_desired", "com_acceleration")):
            self.DeclareVectorOutputPort(
                name, 3,
                lambda context, output, field=field: output.SetFromVector(
                    getattr(self._sample.Eval(context), field)),
                prerequisites_of_calc={self._sample.ticket()})


class SwingFootPlanner(LeafSystem):
    """Desired pose and spatial velocity of both soles (swing arcs and planted feet),
    and the body center's heading, which follows the feet (mean of the soles' yaw).

    .. pydrake_system::

        name: SwingFootPlanner
        output_ports:
        - left_sole_pose_desired       # RigidTransform, sole frame in world
        - left_sole_velocity_desired   # [rad/s, m/s], (omega; v) in world
        - right_sole_pose_desired
        - right_sole_velocity_desired
        - body_orientation_desired     # [rad], roll, pitch, yaw of the body center
    """

    def __init__(self, plan: FootstepPlan, step_height: float):
        super().__init__()
        self._trajectories = [SwingFootTrajectory(plan, side, step_height)
                              for side in (Side.LEFT, Side.RIGHT)]
        # Both feet at one time come from one evaluation of their trajectories.
        self._samples = _time_cache(self, lambda t: [
            trajectory.state_at(t) for trajectory in self._trajectories])
        time_only = {self._samples.ticket()}
        for side in (Side.LEFT, Side.RIGHT):
            prefix = side.name.lower()
            self.DeclareAbstractOutputPort(
                f"{prefix}_sole_pose_desired",
                lambda: AbstractValue.Make(RigidTransform()),
                lambda context, output, side=side: output.set_value(
                    self._pose(self._samples.Eval(context)[side])),
                prerequisites_of_calc=time_only)
            self.DeclareVectorOutputPort(
                f"{prefix}_sole_velocity_desired", 6,
                lambda context, output, side=side: output.SetFromVector(
                    self._velocity(self._samples.Eval(context)[side])),
                prerequisites_of_calc=time_only)
        self.DeclareVectorOutputPort(
            "body_orientation_desired", 3,
            lambda context, output: output.SetFromVector([0.0, 0.0, 0.5 * sum(
                state.yaw for state in self._samples.Eval(context))]),
            prerequisites_of_calc=time_only)

    @staticmethod
    def _pose(state):
        return RigidTransform(RollPitchYaw(0, 0, state.yaw), state.position)

    @staticmethod
    def _velocity(state):
        return np.array([0.0, 0.0, state.yaw_rate, *state.velocity])


def _time_cache(system: LeafSystem, evaluate):
    """A cache entry of `system` holding evaluate(t) at the context's time."""
    return system.DeclareCacheEntry(
        description="sample at the current time",
        value_producer=ValueProducer(
            allocate=lambda: AbstractValue.Make(object()),
            calc=lambda context, value: value.set_value(evaluate(context.get_time()))),
        prerequisites_of_calc={system.time_ticket()})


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
    """The footstep plan and its exact ZMP/CoM plan."""
    footsteps = make_footstep_plan(scenario, steps)
    return footsteps, plan_zmp_and_com(footsteps, scenario.gait)
