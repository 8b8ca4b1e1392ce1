"""The ZmpFilter system: a first-order low-pass filter of a ZMP signal."""

import math

import numpy as np
from pydrake.systems.framework import LeafSystem


class ZmpFilter(LeafSystem):
    """The measured ZMP, low-pass filtered (first order), as the controller's feedback.

    The ZMP holds -c_z cddot / g: fed back through Eq. (31), which commands cdot, it
    makes a derivative feedback of the commanded velocity. Sampled at the control
    period with servo and sensor delays, that loop chatters at the control rate unless
    the ZMP signal is band-limited below it: a time constant tau_f above k_p / omega_n^2
    keeps the loop gain at high frequency below one, and in the rolling-sphere model
    the error dynamics (tau_f + k_p / omega_n^2) s^2 + (1 + k_c tau_f) s + k_c - k_p
    stay stable for any tau_f >= 0. When no foot is loaded (NaN), the filter holds.

    .. pydrake_system::

        name: ZmpFilter
        input_ports:
        - zmp_measured    # [m], NaN when no foot is loaded
        output_ports:
        - zmp_filtered    # [m], (x, y)
    """

    def __init__(self, time_constant: float, period: float, initial_zmp):
        super().__init__()
        self._alpha = self.smoothing(time_constant, period)
        self._measured = self.DeclareVectorInputPort("zmp_measured", 2)
        self._state = self.DeclareDiscreteState(np.asarray(initial_zmp, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("zmp_filtered", self._state)

    @staticmethod
    def smoothing(time_constant: float, period: float) -> float:
        """alpha of x <- x + alpha (u - x): period / time_constant, at most 1."""
        return min(1.0, period / time_constant) if time_constant > 0 else 1.0

    def _update(self, context, discrete_state):
        # Two numbers: Python floats, not numpy's per-call overhead on 2-vectors (the
        # same arithmetic). Drake hands the update the current state, so a hold (NaN
        # in) writes nothing.
        x, y = self._measured.Eval(context).tolist()
        if math.isfinite(x) and math.isfinite(y):
            alpha = self._alpha
            fx, fy = context.get_discrete_state_vector().value().tolist()  # one group
            discrete_state.set_value(self._state, [fx + alpha * (x - fx),
                                                   fy + alpha * (y - fy)])
