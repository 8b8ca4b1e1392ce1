"""A hand pose task for the dance: one arm's hand draws a figure in world, the rest of
the arm (a redundant 7-DOF one) pulled to its nominal posture in the null space.

The hand's position is p(t) = p_nominal + s(t) (amplitude * sin(2 pi t / period +
phase)), per world axis, with the dance's envelope s(t) (it eases in and out), and its
orientation stays the nominal one. Pure functions; the source system that plays it is
drake_walk.systems.HandPoseSource.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from drake_walk.common.errors import InputError


@dataclass
class HandTask:
    """A hand pose trajectory for one arm (a scenario's dance.hand_task)."""

    arm: str = ""  # the arm (a limb name of the robot description)
    amplitude: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m], x y z
    phase: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [rad], x y z
    period: float = 2.0  # [s]

    def validate(self) -> None:
        if not self.arm:
            raise InputError("dance.hand_task.arm is missing: name the arm whose hand "
                             "follows the task")
        for name in ("amplitude", "phase"):
            value = getattr(self, name)
            if len(value) != 3 or not all(math.isfinite(x) for x in value):
                raise InputError(f"dance.hand_task.{name} = {value!r}: must be three "
                                 f"finite numbers (x, y, z)")
        if not (math.isfinite(self.period) and self.period > 0):
            raise InputError(f"dance.hand_task.period = {self.period!r}: must be > 0 s")


def hand_motion(task: HandTask, envelope_values, nominal_position: np.ndarray,
                t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hand's world positions and velocities (N, 3) at dance times t (N,), given the
    envelope (s, ds/dt) at those times."""
    s, ds = envelope_values
    t = np.atleast_1d(np.asarray(t, dtype=float))
    omega = 2 * math.pi / task.period
    amplitude, phase = np.asarray(task.amplitude, float), np.asarray(task.phase, float)
    angle = omega * t[:, None] + phase
    shape, shape_rate = amplitude * np.sin(angle), amplitude * omega * np.cos(angle)
    s, ds = np.atleast_1d(s)[:, None], np.atleast_1d(ds)[:, None]
    positions = np.asarray(nominal_position, float) + s * shape
    return positions, ds * shape + s * shape_rate
