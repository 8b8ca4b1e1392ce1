"""The BodyPush system: a horizontal force on one body for a while (push tests)."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem


class BodyPush(LeafSystem):
    """A horizontal force on one body during a time window (a push test).

    .. pydrake_system::

        name: BodyPush
        output_ports:
        - applied_spatial_force   # list of ExternallyAppliedSpatialForce, for the plant
    """

    def __init__(self, body_index, force_world: np.ndarray, start_time: float,
                 duration: float):
        super().__init__()
        self._body = body_index
        self._force = np.asarray(force_world, dtype=float)
        self._window = (start_time, start_time + duration)
        self.DeclareAbstractOutputPort(
            "applied_spatial_force",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc, prerequisites_of_calc={self.time_ticket()})

    def _calc(self, context, output):
        push = ExternallyAppliedSpatialForce()
        push.body_index = self._body
        push.p_BoBq_B = np.zeros(3)
        start, end = self._window
        force = self._force if start <= context.get_time() < end else np.zeros(3)
        push.F_Bq_W = SpatialForce(np.zeros(3), force)
        output.set_value([push])
