"""A walk command from a script: piecewise constant in time."""

import bisect

import numpy as np
from pydrake.systems.framework import LeafSystem


class ScriptedWalkCommand(LeafSystem):
    """The walk command of a list of (time [s], forward [m/s], lateral [m/s], yaw rate
    [rad/s]) rows: each row holds from its time until the next (zero before the first).

    .. pydrake_system::

        name: ScriptedWalkCommand
        output_ports:
        - walk_command   # forward [m/s], lateral [m/s], yaw rate [rad/s]
    """

    def __init__(self, rows):
        super().__init__()
        rows = [tuple(float(v) for v in row) for row in rows]
        self._times = [row[0] for row in rows]
        self._values = [np.array(row[1:4]) for row in rows]
        self.DeclareVectorOutputPort(
            "walk_command", 3, self._calc, prerequisites_of_calc={self.time_ticket()})

    def command_at(self, t: float) -> np.ndarray:
        k = bisect.bisect_right(self._times, t) - 1
        return self._values[k].copy() if k >= 0 else np.zeros(3)

    def _calc(self, context, output):
        output.SetFromVector(self.command_at(context.get_time()))
