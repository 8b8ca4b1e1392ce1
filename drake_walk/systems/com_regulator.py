"""The ComRegulator system: the dance's CoM feedback, u = k (c^d - c)."""

from pydrake.systems.framework import LeafSystem


class ComRegulator(LeafSystem):
    """Holds the CoM at a point: u = k (c^d - c) in x and y (a walking controller with
    only its CoM term and no reference motion; see WalkingController for Eq. 31).

    .. pydrake_system::

        name: ComRegulator
        input_ports:
        - com_desired            # [m], world
        - com_measured           # [m], world
        output_ports:
        - com_velocity_command   # [m/s], (x, y)
    """

    def __init__(self, gain: float):
        super().__init__()
        self._gain = gain
        self._desired = self.DeclareVectorInputPort("com_desired", 3)
        self._measured = self.DeclareVectorInputPort("com_measured", 3)
        self.DeclareVectorOutputPort(
            "com_velocity_command", 2,
            lambda context, out: out.SetFromVector(self._gain * (
                self._desired.Eval(context)[:2] - self._measured.Eval(context)[:2])))
