"""The dance: dual-arm joint motions like the paper's Fig. 5, and their source system.

Each arm joint follows q_j(t) = q_nominal_j + s(t) (offset + amplitude sin(2 pi t / period
+ phase)), where the envelope s(t) eases in over `ramp_time` at the start and out at the
end, so the dance starts and ends at rest. Pure functions, plus a time-driven LeafSystem.
"""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_walk.errors import InputError

ARM_JOINT_NAMES = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
                   "wrist_yaw", "wrist_pitch")
# Joints about x or z mirror between the arms (the right arm's sign is flipped).
MIRRORED_JOINTS = ("shoulder_roll", "shoulder_yaw", "wrist_yaw")


@dataclass
class ArmJointWave:
    """One joint's motion, the same joint on both arms (mirrored where it must be)."""

    joint: str = "shoulder_pitch"  # one of ARM_JOINT_NAMES
    offset: float = 0.0  # [rad], added to the nominal angle
    amplitude: float = 0.0  # [rad]
    period: float = 2.0  # [s]
    phase: float = 0.0  # [rad]


def _default_waves() -> list[ArmJointWave]:
    # Both arms reach forward together (shoulders to -1 rad and back every 2 s), open,
    # twist and bend: the CoM moves forward by centimetres unless the legs compensate.
    # Periods of 1.6-2 s keep the arms' own momentum from swinging the ZMP by more than
    # the paper's +-1 cm (at 1 s periods it swings by about 2.7 cm).
    quarter = -math.pi / 2  # each motion starts at its nominal angle
    return [
        ArmJointWave("shoulder_pitch", offset=-0.5, amplitude=0.5, period=2.0,
                     phase=quarter),
        ArmJointWave("shoulder_roll", offset=0.25, amplitude=0.25, period=2.0,
                     phase=quarter),
        ArmJointWave("shoulder_yaw", offset=0.0, amplitude=0.4, period=1.6),
        ArmJointWave("elbow", offset=-0.5, amplitude=0.5, period=2.0, phase=quarter),
    ]


@dataclass
class DanceConfig:
    """The dance of the paper's first experiment (Sec. VI, Figs. 5 and 6)."""

    # The robot first settles onto its servos from the nominal posture; the arms start
    # moving, and the metrics start counting, at start_time.
    start_time: float = 1.0  # [s]
    duration: float = 12.0  # [s], of the dance itself, after start_time
    ramp_time: float = 1.0  # [s], ease in at the start and out at the end
    com_gain: float = 1.0  # [1/s], CoM regulation on the encoder estimate
    waves: list[ArmJointWave] = field(default_factory=_default_waves)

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
        for i, wave in enumerate(self.waves):
            if wave.joint not in ARM_JOINT_NAMES:
                raise InputError(
                    f"dance.waves[{i}].joint = {wave.joint!r}: must be one of "
                    f"{', '.join(ARM_JOINT_NAMES)}")
            if not (math.isfinite(wave.period) and wave.period > 0):
                raise InputError(
                    f"dance.waves[{i}].period = {wave.period!r}: must be > 0 s")
            for name in ("offset", "amplitude", "phase"):
                if not math.isfinite(getattr(wave, name)):
                    raise InputError(f"dance.waves[{i}].{name} must be finite")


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


def arm_motion(config: DanceConfig, nominal_arms: np.ndarray, t: np.ndarray):
    """Arm joint positions and velocities (N, 12): left arm then right, joint order
    ARM_JOINT_NAMES, for simulation times t (N,); at rest before config.start_time."""
    t = np.atleast_1d(np.asarray(t, dtype=float)) - config.start_time
    s, ds = envelope(t, config.duration, config.ramp_time)
    positions = np.tile(np.asarray(nominal_arms, dtype=float), (len(t), 1))
    velocities = np.zeros_like(positions)
    for wave in config.waves:
        j = ARM_JOINT_NAMES.index(wave.joint)
        omega = 2 * math.pi / wave.period
        shape = wave.offset + wave.amplitude * np.sin(omega * t + wave.phase)
        shape_rate = wave.amplitude * omega * np.cos(omega * t + wave.phase)
        delta, delta_rate = s * shape, ds * shape + s * shape_rate
        for arm, column in ((0, j), (1, 6 + j)):
            sign = -1.0 if arm == 1 and wave.joint in MIRRORED_JOINTS else 1.0
            positions[:, column] += sign * delta
            velocities[:, column] += sign * delta_rate
    return positions, velocities


class ArmDanceSource(LeafSystem):
    """The dance's arm joint references as a time-driven source (paper Fig. 5).

    .. pydrake_system::

        name: ArmDanceSource
        output_ports:
        - arm_positions_desired    # [rad], left arm then right arm (12)
        - arm_velocities_desired   # [rad/s] (12)
    """

    def __init__(self, config: DanceConfig, nominal_arms: np.ndarray):
        super().__init__()
        self._config = config
        self._nominal = np.asarray(nominal_arms, dtype=float)
        time_only = {self.time_ticket()}
        self.DeclareVectorOutputPort(
            "arm_positions_desired", 12,
            lambda context, out: out.SetFromVector(self._sample(context)[0]),
            prerequisites_of_calc=time_only)
        self.DeclareVectorOutputPort(
            "arm_velocities_desired", 12,
            lambda context, out: out.SetFromVector(self._sample(context)[1]),
            prerequisites_of_calc=time_only)

    def _sample(self, context):
        positions, velocities = arm_motion(self._config, self._nominal,
                                           np.array([context.get_time()]))
        return positions[0], velocities[0]
