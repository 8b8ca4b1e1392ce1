"""The ZMP planner of the paper's Fig. 4: the desired ZMP of a footstep plan.

A stateless, time-driven LeafSystem over a precomputed `ZmpComPlan` (the exact
closed-form plan of `drake_walk.gait.com_plan`). Not to be confused with
`pydrake.planning.ZmpPlanner`, Drake's LQR-based planner: ours is closed form.
"""

from pydrake.systems.framework import LeafSystem

from drake_walk.gait.com_plan import ZmpComPlan
from drake_walk.systems.time_cache import time_cache


class FootstepZmpPlanner(LeafSystem):
    """The desired ZMP of a footstep plan and its support phase (paper Fig. 2, Eq. 4, 9).

    The ZMP is constant at the support sole's center in single support and moves
    linearly in double support (where it equals the CoM, as in the paper). zmp_desired
    is its (x, y); for soles at heights the plan's ZMP height p_z is
    `ZmpComPlan.zmp_height` (the consumers of this port are planar).

    .. pydrake_system::

        name: FootstepZmpPlanner
        output_ports:
        - zmp_desired      # [m], (x, y) in world (height: plan.zmp_height)
        - support_phase    # 0 double support, 1 left foot, 2 right foot
    """

    def __init__(self, plan: ZmpComPlan):
        super().__init__()
        self._plan = plan
        self._sample = time_cache(self, plan.sample)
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


