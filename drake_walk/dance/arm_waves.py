"""The dance: dual-arm joint motions like the paper's Fig. 5, and their source system.

Each arm joint follows q_j(t) = q_nominal_j + s(t) (offset + amplitude sin(2 pi t / period
+ phase)), where the envelope s(t) eases in over `ramp_time` at the start and out at the
end, so the dance starts and ends at rest. Pure functions: the source system that plays
them is drake_walk.systems.ArmDanceSource.
"""

import math
from dataclasses import dataclass

import numpy as np

from drake_walk.common.errors import InputError


@dataclass
class ArmJointWave:
    """One joint's motion, the same joint on every arm (mirrored where it must be)."""

    joint: str = ""  # an arm joint label of the robot description (arm_joint_labels)
    offset: float = 0.0  # [rad], added to the nominal angle
    amplitude: float = 0.0  # [rad]
    period: float = 2.0  # [s]
    phase: float = 0.0  # [rad]

    def validate(self, where: str) -> None:
        """InputError naming the first field of the wave at `where` (`dance.waves[0]`)
        that no joint can follow: a period that is not a positive time (the wave
        divides by it), an angle that is not finite."""
        if not (math.isfinite(self.period) and self.period > 0):
            raise InputError(f"{where}.period = {self.period!r}: must be > 0 s")
        for name in ("offset", "amplitude", "phase"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise InputError(f"{where}.{name} = {value!r}: must be finite")
        # (Offset and amplitude are judged against the joints' limits before a dance;
        # a phase beyond a turn is rounding noise in sin(): 1e300 rad is no phase.)
        if abs(self.phase) > 2 * math.pi:
            raise InputError(f"{where}.phase = {self.phase!r}: must be within +-2 pi "
                             f"rad")


def envelope(t: np.ndarray, duration: float, ramp_time: float):
    """s(t) and ds/dt: 0 -> 1 over the first ramp_time, 1 -> 0 over the last (quintic)."""
    t = np.asarray(t, dtype=float)
    tau_in = np.clip(t / ramp_time, 0.0, 1.0)
    tau_out = np.clip((duration - t) / ramp_time, 0.0, 1.0)

    def ease(tau):
        return tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2

    s_in, ds_in = ease(tau_in)
    s_out, ds_out = ease(tau_out)
    inside_in = (t > 0) & (t < ramp_time)
    inside_out = (t > duration - ramp_time) & (t < duration)
    s = s_in * s_out
    ds = (np.where(inside_in, ds_in / ramp_time, 0.0) * s_out
          - s_in * np.where(inside_out, ds_out / ramp_time, 0.0))
    return s, ds


@dataclass(frozen=True)
class ArmLayout:
    """How a robot's arm joints line up for a dance: the label of each joint by its
    place in an arm chain (the same on every arm), and per arm the sign each wave takes
    on each joint (-1 where the joint mirrors about the sagittal plane)."""

    labels: tuple[str, ...]
    mirror_signs: tuple[tuple[float, ...], ...]  # one row per arm

    @property
    def size(self) -> int:
        """The number of arm joints, all arms together."""
        return sum(len(signs) for signs in self.mirror_signs)

    def check_waves(self, waves: list[ArmJointWave], where: str = "dance.waves") -> None:
        for i, wave in enumerate(waves):
            if wave.joint not in self.labels:
                raise InputError(
                    f"{where}[{i}].joint = {wave.joint!r}: must be one of "
                    f"{', '.join(self.labels) or '(this robot has no arm joint labels)'}")


def arm_motion(config, waves: list[ArmJointWave], layout: ArmLayout,
               nominal_arms: np.ndarray, t: np.ndarray):
    """Arm joint positions and velocities (N, layout.size): arm after arm, each in its
    chain order, for simulation times t (N,); at rest before config.start_time.
    `config` gives the timing: start_time, duration and ramp_time [s] (a
    drake_walk.config.DanceConfig)."""
    t = np.atleast_1d(np.asarray(t, dtype=float)) - config.start_time
    s, ds = envelope(t, config.duration, config.ramp_time)
    positions = np.tile(np.asarray(nominal_arms, dtype=float), (len(t), 1))
    velocities = np.zeros_like(positions)
    arm_starts = np.cumsum([0] + [len(signs) for signs in layout.mirror_signs])
    for wave in waves:
        j = layout.labels.index(wave.joint)
        omega = 2 * math.pi / wave.period
        shape = wave.offset + wave.amplitude * np.sin(omega * t + wave.phase)
        shape_rate = wave.amplitude * omega * np.cos(omega * t + wave.phase)
        delta, delta_rate = s * shape, ds * shape + s * shape_rate
        for arm, signs in enumerate(layout.mirror_signs):
            column = arm_starts[arm] + j
            positions[:, column] += signs[j] * delta
            velocities[:, column] += signs[j] * delta_rate
    return positions, velocities
