"""A walk command from a person at a Meshcat browser: sliders and keys."""

import numpy as np
from pydrake.systems.framework import LeafSystem

# The Meshcat controls: a slider per speed (with the keys that move it by one step) and
# a stop button. Arrows go and turn; A / D step sideways; Space stops.
SLIDERS = (
    # (name, step, decrement key, increment key)
    ("forward [m/s]", 0.01, "ArrowDown", "ArrowUp"),
    ("lateral [m/s]", 0.01, "KeyD", "KeyA"),
    ("yaw rate [rad/s]", 0.05, "ArrowRight", "ArrowLeft"),
)
STOP_BUTTON = "stop (Space)"


class MeshcatWalkCommand(LeafSystem):
    """The walk command set on Meshcat sliders (forward, lateral, yaw rate; arrow keys
    and A / D move them) and a stop button (Space) that puts them all to zero. The
    sliders span the robot's limits. Read every `period` [s] into the state, so the
    output is a function of the context.

    .. pydrake_system::

        name: MeshcatWalkCommand
        output_ports:
        - walk_command   # forward [m/s], lateral [m/s], yaw rate [rad/s]
    """

    def __init__(self, meshcat, bounds, period: float = 0.05):
        """bounds: (2, 3) lower and upper command limits (StepLimits.command_bounds)."""
        super().__init__()
        self._meshcat = meshcat
        bounds = np.asarray(bounds, dtype=float)
        self._names = [name for name, *_ in SLIDERS]
        for (name, step, down, up), low, high in zip(SLIDERS, bounds[0], bounds[1]):
            # Slider ends on the step grid, inside the limits (the planner clips anyway).
            low = np.ceil(low / step - 1e-9) * step
            high = np.floor(high / step + 1e-9) * step
            meshcat.AddSlider(name, low, high, step, 0.0, decrement_keycode=down,
                              increment_keycode=up)
        meshcat.AddButton(STOP_BUTTON, "Space")
        self._command_index = self.DeclareDiscreteState(3)
        self._clicks_index = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("walk_command", self._command_index)

    def _update(self, context, discrete_state):
        clicks = self._meshcat.GetButtonClicks(STOP_BUTTON)
        seen = context.get_discrete_state(self._clicks_index).value()[0]
        if clicks != seen:  # stop: every slider back to zero
            for name in self._names:
                self._meshcat.SetSliderValue(name, 0.0)
            discrete_state.get_mutable_vector(self._clicks_index).SetFromVector(
                [float(clicks)])
        discrete_state.get_mutable_vector(self._command_index).SetFromVector(
            [self._meshcat.GetSliderValue(name) for name in self._names])

    def remove_controls(self) -> None:
        """Takes the sliders and the button off the Meshcat page."""
        for name in self._names:
            self._meshcat.DeleteSlider(name)
        self._meshcat.DeleteButton(STOP_BUTTON)
