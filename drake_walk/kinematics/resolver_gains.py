"""Gains of the kinematic resolver's closed-loop kinematics (a scenario section)."""

import dataclasses
import math
from dataclasses import dataclass

from drake_walk.common.errors import InputError


@dataclass
class ResolverGains:
    """How fast the commanded model's task errors are fed back [1/s] (NOTES.md: closed-
    loop kinematics keeps integration from drifting)."""

    foot_position: float = 40.0
    foot_orientation: float = 40.0
    body_orientation: float = 20.0
    com_height: float = 20.0
    arm_joints: float = 40.0

    def validate(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"resolver.{f.name} = {value!r}: must be >= 0 1/s")
