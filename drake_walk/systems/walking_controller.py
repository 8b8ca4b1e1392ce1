"""The WalkingController system: CoM/ZMP feedback of paper Sec. V (Eq. 31).

The gain conditions and the algebra of its stability are in drake_walk.control.gains.
"""

import warnings

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_walk.control.gains import (
    AXES,
    GainConditionWarning,
    check_gains,
    control_law,
    per_axis,
    require_omega,
)
from drake_walk.common.errors import InputError

# ---------------------------------------------------------------------------------------
# Pure functions.
# ---------------------------------------------------------------------------------------


# ---------------------------------------------------------------------------------------
# The system.
# ---------------------------------------------------------------------------------------


class WalkingController(LeafSystem):
    """The walking controller of paper Fig. 4 / Eq. (31), per axis x and y; no state.

    com_velocity_command = cdot^d - k_p (p^d - p) + k_c (c^d - c)   [m/s]

    .. pydrake_system::

        name: walking_controller
        input_ports:
        - com_desired            # c^d [m], (x, y, z); z is not used
        - com_velocity_desired   # cdot^d [m/s], (x, y, z); z is not used
        - zmp_desired            # p^d [m], (x, y)
        - com_measured           # c [m], (x, y, z); z is not used
        - zmp_measured           # p [m], (x, y)
        output_ports:
        - com_velocity_command   # u [m/s], (x, y)

    Gains k_p, k_c [1/s] are per axis (x, y), omega_n = sqrt(g/c_z) [rad/s]. At
    construction each axis goes through `check_gains` (InputError for unstable gains,
    `GainConditionWarning` outside Eq. 32 / Remark 1) unless `validate=False` (used to
    show a divergent pair in `drake_walk.stability`). With `feedforward_only=True` the
    gains must be zero and u = cdot^d: the open-loop baseline; the output then depends
    only on com_velocity_desired.
    """

    def __init__(self, k_p, k_c, omega_n, feedforward_only=False, validate=True):
        super().__init__()
        self._k_p = per_axis("k_p", k_p)
        self._k_c = per_axis("k_c", k_c)
        self._gains = (self._k_p.tolist(), self._k_c.tolist())
        self._omega_n = require_omega(omega_n)
        self._feedforward_only = bool(feedforward_only)
        if self._feedforward_only:
            if np.any(self._k_p != 0) or np.any(self._k_c != 0):
                raise InputError(
                    f"feedforward_only with gains k_p = {self._k_p.tolist()}, k_c = "
                    f"{self._k_c.tolist()}: the feed-forward baseline needs all gains 0")
        elif validate:
            for i, axis in enumerate(AXES):
                for message in check_gains(self._k_p[i], self._k_c[i], self._omega_n, axis):
                    warnings.warn(message, GainConditionWarning, stacklevel=2)
        self._com_desired = self.DeclareVectorInputPort("com_desired", 3)
        self._com_velocity_desired = self.DeclareVectorInputPort("com_velocity_desired", 3)
        self._zmp_desired = self.DeclareVectorInputPort("zmp_desired", 2)
        self._com_measured = self.DeclareVectorInputPort("com_measured", 3)
        self._zmp_measured = self.DeclareVectorInputPort("zmp_measured", 2)
        if self._feedforward_only:
            prerequisites = {self.input_port_ticket(self._com_velocity_desired.get_index())}
        else:
            prerequisites = {self.all_input_ports_ticket()}
        self.DeclareVectorOutputPort(
            "com_velocity_command", 2, self._calc_command,
            prerequisites_of_calc=prerequisites)
        self.set_name("walking_controller")

    @property
    def k_p(self):
        return self._k_p.copy()

    @property
    def k_c(self):
        return self._k_c.copy()

    @property
    def omega_n(self):
        return self._omega_n

    def _calc_command(self, context, output):
        velocity_desired = self._com_velocity_desired.Eval(context)[:2]
        if self._feedforward_only:
            output.SetFromVector(velocity_desired)
            return
        # Eq. (31) per axis in Python floats (numpy's per-call cost on 2-vectors is
        # most of it; the arithmetic is the same, in the same order).
        cx, cy, _ = self._com_desired.Eval(context).tolist()
        vx, vy = velocity_desired.tolist()
        dx, dy = self._zmp_desired.Eval(context).tolist()
        mx, my, _ = self._com_measured.Eval(context).tolist()
        px, py = self._zmp_measured.Eval(context).tolist()
        (kpx, kpy), (kcx, kcy) = self._gains
        output.SetFromVector([control_law(cx, vx, dx, mx, px, kpx, kcx),
                              control_law(cy, vy, dy, my, py, kpy, kcy)])
