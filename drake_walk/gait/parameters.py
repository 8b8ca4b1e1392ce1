"""The paper's gait: parameters, natural frequency, and the periodic ZMP/CoM solution.

Pure functions, no simulator (paper Sec. II-III, Eq. 1-13).
"""

import math
from dataclasses import dataclass

from drake_walk.common.errors import InputError


@dataclass
class GaitParameters:
    """The gait of paper Sec. III; defaults are the paper's Sec. VI values. SI units."""

    step_period: float = 1.0  # T [s]
    double_support_change_time: float = 0.1  # t_d [s]
    half_step_width: float = 0.09  # A [m]
    half_step_length: float = 0.1  # B [m]; < 0 walks backwards
    com_height: float = 0.687  # c_z [m]

    def validate(self) -> None:
        """Raises InputError naming the first field that is out of its valid range."""
        T, t_d = self.step_period, self.double_support_change_time
        if not (math.isfinite(T) and T > 0):
            raise InputError(f"gait.step_period = {T!r}: must be a finite number > 0 s")
        if not (math.isfinite(t_d) and 0 < t_d < T / 2):
            raise InputError(
                f"gait.double_support_change_time = {t_d!r}: must be in (0, "
                f"step_period/2) = (0, {T / 2:g}) s")
        if not (math.isfinite(self.half_step_width) and self.half_step_width >= 0):
            raise InputError(
                f"gait.half_step_width = {self.half_step_width!r}: must be a finite number >= 0 m")
        # B < 0 walks backwards: the plan (com_plan) is exact for any footsteps.
        if not math.isfinite(self.half_step_length):
            raise InputError(
                f"gait.half_step_length = {self.half_step_length!r}: must be a finite "
                f"number [m] (< 0 walks backwards)")
        if not (math.isfinite(self.com_height) and self.com_height > 0):
            raise InputError(f"gait.com_height = {self.com_height!r}: must be a finite number > 0 m")


# ---------------------------------------------------------------------------------------
# The paper's periodic solution (Sec. III, Eq. 4-13).
# ---------------------------------------------------------------------------------------

GRAVITY = 9.81
"""Gravitational acceleration g [m/s^2] used throughout (the paper's value)."""


def natural_frequency(com_height: float, gravity: float = GRAVITY) -> float:
    """omega_n = sqrt(g / c_z) [rad/s] of the rolling-sphere model (paper Eq. 3)."""
    if not (math.isfinite(com_height) and com_height > 0):
        raise InputError(f"com_height = {com_height!r}: must be a finite value > 0 m")
    if not (math.isfinite(gravity) and gravity > 0):
        raise InputError(f"gravity = {gravity!r}: must be a finite value > 0 m/s^2")
    return math.sqrt(gravity / com_height)


