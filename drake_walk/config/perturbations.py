"""Perturbation settings of a scenario: model error, sensor noise and delay, ground.

Plain dataclasses (the scenario's fields `model_error`, `sensors`, `ground`); the
simulated plant applies them (`drake_walk.plant.ground`, `drake_walk.plant.disturbances`). The defaults perturb
nothing. Pushes are `walk.push` (drake_walk.config.scenario.PushConfig).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from drake_walk.common.errors import InputError
from drake_walk.config.terrain import (
    RampConfig,
    StairsConfig,
    StepConfig,
    validate_features,
)


def _finite(name: str, value, minimum: float | None = None) -> None:
    if not math.isfinite(value) or (minimum is not None and value < minimum):
        bound = f" >= {minimum:g}" if minimum is not None else ""
        raise InputError(f"{name} = {value!r}: must be a finite number{bound}")


@dataclass
class ModelErrorConfig:
    """The simulated robot differs from the controller's nominal model."""

    # Each link's mass and rotational inertia scaled by its own 1 + u, u drawn
    # uniformly in [-mass_scale, mass_scale] (0.1: +-10 %), from `seed`.
    mass_scale: float = 0.0
    # The whole robot's CoM moved by this, in the body center's frame [m] (the body
    # center link's own CoM is moved by com_shift * total mass / its mass).
    com_shift: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    seed: int = 0

    def active(self) -> bool:
        return self.mass_scale != 0.0 or any(v != 0.0 for v in self.com_shift)

    def validate(self) -> None:
        _finite("model_error.mass_scale", self.mass_scale, 0.0)
        if self.mass_scale >= 1.0:
            raise InputError(f"model_error.mass_scale = {self.mass_scale!r}: must be "
                             f"< 1 (a scale of 1 + u with |u| < 1 keeps masses > 0)")
        if len(self.com_shift) != 3 or not all(math.isfinite(v) for v in self.com_shift):
            raise InputError(f"model_error.com_shift = {self.com_shift!r}: must be "
                             f"three finite numbers [x, y, z] in m")


@dataclass
class SensorConfig:
    """What the controller measures, made worse: encoder noise and a delay."""

    joint_position_noise: float = 0.0  # [rad], standard deviation per joint encoder
    contact_force_noise: float = 0.0  # [N], standard deviation per force component
    # Both measurements (joint encoders, contact forces) reach the estimators this
    # late [s]; rounded to whole control periods.
    delay: float = 0.0
    seed: int = 0

    def active(self) -> bool:
        return (self.joint_position_noise != 0.0 or self.contact_force_noise != 0.0
                or self.delay != 0.0)

    def validate(self) -> None:
        _finite("sensors.joint_position_noise", self.joint_position_noise, 0.0)
        _finite("sensors.contact_force_noise", self.contact_force_noise, 0.0)
        _finite("sensors.delay", self.delay, 0.0)


@dataclass
class GroundConfig:
    """The ground under the robot: a floor at z = 0 (tilted, with tiles: both unknown to
    the controller) and features along x (ramps, stairs, steps; known to the planners
    unless their `known` is false; drake_walk.config.terrain)."""

    friction: float = 1.0  # Coulomb coefficient (static and dynamic)
    # The ground's tilt about world x then y, through the origin [degrees].
    tilt_degrees: list[float] = field(default_factory=lambda: [0.0, 0.0])
    # Unevenness: under each planned footstep a tile of random height, uniform in
    # [0, unevenness] [m], from `seed` (0: flat).
    unevenness: float = 0.0
    seed: int = 0
    ramps: list[RampConfig] = field(default_factory=list)
    stairs: list[StairsConfig] = field(default_factory=list)
    steps: list[StepConfig] = field(default_factory=list)

    def validate(self) -> None:
        _finite("ground.friction", self.friction, 0.0)
        if self.friction <= 0:
            raise InputError(f"ground.friction = {self.friction!r}: must be > 0")
        if len(self.tilt_degrees) != 2 or not all(
                math.isfinite(v) and abs(v) < 45 for v in self.tilt_degrees):
            raise InputError(f"ground.tilt_degrees = {self.tilt_degrees!r}: must be "
                             f"two angles [about x, about y] within +-45 degrees")
        _finite("ground.unevenness", self.unevenness, 0.0)
        if self.unevenness > 0.1:
            raise InputError(f"ground.unevenness = {self.unevenness!r}: must be <= "
                             f"0.1 m (small steps under the soles)")
        validate_features(self)


def ground_height(tilt_degrees, x, y):
    """The tilted ground's height [m] at world (x, y): the plane through the origin
    rotated about x then y by `tilt_degrees` (see GroundConfig; flat: 0)."""
    about_x, about_y = (math.radians(a) for a in tilt_degrees)
    # The plane's normal: R_y(about_y) R_x(about_x) e_z (Drake's RollPitchYaw order).
    normal = np.array([math.cos(about_x) * math.sin(about_y), -math.sin(about_x),
                       math.cos(about_x) * math.cos(about_y)])
    return -(normal[0] * np.asarray(x) + normal[1] * np.asarray(y)) / normal[2]
