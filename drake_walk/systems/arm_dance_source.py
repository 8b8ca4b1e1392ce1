"""The ArmDanceSource system: the dance's arm joint references, against time."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_walk.config.dance import DanceConfig
from drake_walk.dance.arm_waves import ArmJointWave, ArmLayout, arm_motion


class ArmDanceSource(LeafSystem):
    """The dance's arm joint references as a time-driven source (paper Fig. 5).

    .. pydrake_system::

        name: ArmDanceSource
        output_ports:
        - arm_positions_desired    # [rad], arm after arm, each in chain order
        - arm_velocities_desired   # [rad/s], the same joints
    """

    def __init__(self, config: DanceConfig, waves: list[ArmJointWave],
                 layout: ArmLayout, nominal_arms: np.ndarray):
        """`waves` are the arm motions (config.waves, or the robot's own dance) over the
        arm joints of `layout`, about their nominal angles `nominal_arms` [rad]."""
        super().__init__()
        layout.check_waves(waves)
        self._config = config
        self._waves = list(waves)
        self._layout = layout
        self._nominal = np.asarray(nominal_arms, dtype=float)
        time_only = {self.time_ticket()}
        self.DeclareVectorOutputPort(
            "arm_positions_desired", layout.size,
            lambda context, out: out.SetFromVector(self._sample(context)[0]),
            prerequisites_of_calc=time_only)
        self.DeclareVectorOutputPort(
            "arm_velocities_desired", layout.size,
            lambda context, out: out.SetFromVector(self._sample(context)[1]),
            prerequisites_of_calc=time_only)

    def _sample(self, context):
        positions, velocities = arm_motion(self._config, self._waves, self._layout,
                                           self._nominal, np.array([context.get_time()]))
        return positions[0], velocities[0]
