"""The FixedLegsCommand system: the dance without compensation (legs held still)."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class FixedLegsCommand(LeafSystem):
    """Servo commands with the legs held at a fixed posture and the arms following
    their references (the uncompensated baseline).

    .. pydrake_system::

        name: FixedLegsCommand
        input_ports:
        - arm_positions_desired   # [rad], arm after arm (len(arm_q_indices))
        - arm_velocities_desired  # [rad/s]
        output_ports:
        - servo_state_desired     # [rad, rad/s], (q; v) of the actuated joints
    """

    def __init__(self, q_fixed: np.ndarray, arm_q_indices: np.ndarray,
                 actuated_v_indices: np.ndarray, num_velocities: int):
        super().__init__()
        self._q_fixed = np.asarray(q_fixed, dtype=float)
        self._arm_q = np.asarray(arm_q_indices, dtype=int)
        self._actuated_v = np.asarray(actuated_v_indices, dtype=int)
        self._nv = num_velocities
        self._positions = self.DeclareVectorInputPort("arm_positions_desired", len(self._arm_q))
        self._velocities = self.DeclareVectorInputPort("arm_velocities_desired", len(self._arm_q))
        self.DeclareVectorOutputPort("servo_state_desired", 2 * len(self._actuated_v),
                                     self._calc)

    def _calc(self, context, output):
        q = self._q_fixed.copy()
        v = np.zeros(self._nv)
        q[self._arm_q] = self._positions.Eval(context)
        v[self._arm_q - 1] = self._velocities.Eval(context)  # joints: v index = q - 1
        output.SetFromVector(np.concatenate([q[self._actuated_v + 1],
                                             v[self._actuated_v]]))
