"""The dance section of a scenario: which arm motion, when, and how the CoM is held."""

import math
import typing
from dataclasses import dataclass

from drake_walk.dance.arm_waves import ArmJointWave
from drake_walk.dance.hand_task import HandTask
from drake_walk.common.errors import InputError


@dataclass
class DanceConfig:
    """The dance of the paper's first experiment (Sec. VI, Figs. 5 and 6)."""

    # The robot first settles onto its servos from the nominal posture; the arms start
    # moving, and the metrics start counting, at start_time.
    start_time: float = 1.0  # [s]
    duration: float = 12.0  # [s], of the dance itself, after start_time
    ramp_time: float = 1.0  # [s], ease in at the start and out at the end
    com_gain: float = 1.0  # [1/s], CoM regulation on the encoder estimate
    # The arm motions; unset (null): the robot's own dance (its description's
    # `dance`); an empty list: no arm motion.
    waves: typing.Optional[list[ArmJointWave]] = None
    # One arm's hand follows a pose trajectory instead of its waves (resolved as an
    # end-point motion; a 7-DOF arm's null space pulls it to its nominal posture).
    hand_task: typing.Optional[HandTask] = None

    def waves_for(self, robot_dance: list[ArmJointWave]) -> list[ArmJointWave]:
        """The waves to dance: these, or the robot's own dance when none are set."""
        return robot_dance if self.waves is None else self.waves

    def validate(self) -> None:
        if not (math.isfinite(self.start_time) and self.start_time >= 0):
            raise InputError(f"dance.start_time = {self.start_time!r}: must be >= 0 s")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise InputError(f"dance.duration = {self.duration!r}: must be > 0 s")
        if not (math.isfinite(self.ramp_time) and 0 < self.ramp_time
                <= self.duration / 2):
            raise InputError(
                f"dance.ramp_time = {self.ramp_time!r}: must be in (0, duration/2] = "
                f"(0, {self.duration / 2:g}] s")
        if not (math.isfinite(self.com_gain) and self.com_gain >= 0):
            raise InputError(f"dance.com_gain = {self.com_gain!r}: must be >= 0 1/s")
        if self.hand_task is not None:
            self.hand_task.validate()
        for i, wave in enumerate(self.waves or []):
            wave.validate(f"dance.waves[{i}]")
