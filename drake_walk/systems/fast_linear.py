"""The linear blocks of Fig. 4 as Drake C++ primitives, behind the reference's ports.

- Eq. (31), u = cdot^d - k_p (p^d - p) + k_c (c^d - c), is one linear gain on the
  stacked inputs: a Multiplexer of the five input ports and a MatrixGain, in a Diagram
  named and ported like `WalkingController` (its gain conditions are checked by
  building the reference, so both refuse and warn alike).
- The ZMP filter, x <- x + alpha (u - x), is a discrete LinearSystem at the control
  period, for a signal that is never NaN (the desired ZMP). The reference `ZmpFilter`
  holds on NaN (no foot loaded); a LinearSystem cannot, so the measured ZMP keeps it.
"""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LinearSystem, MatrixGain, Multiplexer

from drake_walk.systems.walking_controller import WalkingController
from drake_walk.systems.zmp_filter import ZmpFilter

# The controller's input ports, in the reference's order, and their sizes.
CONTROLLER_INPUTS = (("com_desired", 3), ("com_velocity_desired", 3),
                     ("zmp_desired", 2), ("com_measured", 3), ("zmp_measured", 2))


def eq31_matrix(k_p, k_c) -> np.ndarray:
    """D (2, 13) with u = D [c^d; cdot^d; p^d; c; p] (Eq. 31, x and y)."""
    k_p, k_c = np.diag(k_p), np.diag(k_c)
    eye, z3 = np.eye(2), np.zeros((2, 1))
    return np.hstack([k_c, z3, eye, z3, -k_p, -k_c, z3, k_p])


def make_fast_walking_controller(k_p, k_c, omega_n, feedforward_only=False,
                                 validate=True, name: str = "walking_controller"):
    """A Diagram named and ported like WalkingController(k_p, k_c, omega_n, ...)."""
    reference = WalkingController(k_p, k_c, omega_n, feedforward_only=feedforward_only,
                                  validate=validate)  # checks the gains, as the reference
    builder = DiagramBuilder()
    stack = builder.AddNamedSystem(
        "eq31_inputs", Multiplexer([size for _, size in CONTROLLER_INPUTS]))
    gain = builder.AddNamedSystem(
        "eq31_gain", MatrixGain(eq31_matrix(reference.k_p, reference.k_c)))
    builder.Connect(stack.get_output_port(), gain.get_input_port())
    for index, (port, _) in enumerate(CONTROLLER_INPUTS):
        builder.ExportInput(stack.get_input_port(index), port)
    builder.ExportOutput(gain.get_output_port(), "com_velocity_command")
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram


def make_fast_zmp_filter(time_constant: float, period: float, initial_zmp, name: str):
    """A Diagram named `name` and ported like ZmpFilter (zmp_measured -> zmp_filtered)
    for an input that is never NaN: x <- (1 - alpha) x + alpha u, y = x."""
    alpha = ZmpFilter.smoothing(time_constant, period)
    builder = DiagramBuilder()
    system = builder.AddNamedSystem("first_order_lowpass", LinearSystem(
        A=(1.0 - alpha) * np.eye(2), B=alpha * np.eye(2), C=np.eye(2),
        D=np.zeros((2, 2)), time_period=period))
    system.configure_default_state(np.asarray(initial_zmp, dtype=float))
    builder.ExportInput(system.get_input_port(), "zmp_measured")
    builder.ExportOutput(system.get_output_port(), "zmp_filtered")
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram
