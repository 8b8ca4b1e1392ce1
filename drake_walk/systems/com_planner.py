"""The CoM planner of the paper's Fig. 4: the desired CoM, closed form (Eq. 5-13)."""

from pydrake.systems.framework import LeafSystem

from drake_walk.gait.com_plan import ZmpComPlan
from drake_walk.systems.time_cache import time_cache


class ComPlanner(LeafSystem):
    """The desired CoM from the planned ZMP, in closed form (paper Sec. III, Eq. 5-13).

    Per plan segment c(t) = p(t) + a cosh(omega_n t) + b sinh(omega_n t); the CoM
    height is the constant c_z of the rolling-sphere model (Eq. 1-3) on flat ground,
    and c_z + p_z(t) + the same closed form for soles at heights (gait.com_plan), so
    com_desired z and its derivatives follow stairs and ramps.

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
        self._sample = time_cache(self, plan.sample)
        for name, field in (("com_desired", "com"),
                            ("com_velocity_desired", "com_velocity"),
                            ("com_acceleration_desired", "com_acceleration")):
            self.DeclareVectorOutputPort(
                name, 3,
                lambda context, output, field=field: output.SetFromVector(
                    getattr(self._sample.Eval(context), field)),
                prerequisites_of_calc={self._sample.ticket()})
