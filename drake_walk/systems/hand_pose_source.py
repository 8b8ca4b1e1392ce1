"""The HandPoseSource system: a dance's hand pose task, against time."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_walk.config.dance import DanceConfig
from drake_walk.dance.arm_waves import envelope
from drake_walk.dance.hand_task import HandTask, hand_motion


class HandPoseSource(LeafSystem):
    """One hand's desired world pose and velocity (drake_walk.dance.hand_task): the
    nominal hand pose, its position moved by the task, at rest before the dance starts.

    .. pydrake_system::

        name: HandPoseSource
        output_ports:
        - hand_pose_desired       # RigidTransform, in world
        - hand_velocity_desired   # [rad/s, m/s], (omega; v) in world
    """

    def __init__(self, config: DanceConfig, task: HandTask, nominal_pose: RigidTransform):
        super().__init__()
        self._config, self._task = config, task
        self._nominal = RigidTransform(nominal_pose)
        time_only = {self.time_ticket()}
        self.DeclareAbstractOutputPort(
            "hand_pose_desired", lambda: AbstractValue.Make(RigidTransform()),
            self._calc_pose, prerequisites_of_calc=time_only)
        self.DeclareVectorOutputPort(
            "hand_velocity_desired", 6, self._calc_velocity,
            prerequisites_of_calc=time_only)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Hand positions and linear velocities (N, 3) at simulation times t."""
        t = np.atleast_1d(np.asarray(t, dtype=float)) - self._config.start_time
        values = envelope(t, self._config.duration, self._config.ramp_time)
        return hand_motion(self._task, values, self._nominal.translation(), t)

    def _calc_pose(self, context, output):
        position, _ = self.sample(context.get_time())
        output.set_value(RigidTransform(self._nominal.rotation(), position[0]))

    def _calc_velocity(self, context, output):
        _, velocity = self.sample(context.get_time())
        output.SetFromVector(np.concatenate([np.zeros(3), velocity[0]]))
