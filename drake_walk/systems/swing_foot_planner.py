"""The swing-foot planner: sole poses and velocities of a footstep plan, in world."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_walk.gait.footsteps import FootstepPlan, Side
from drake_walk.gait.swing import (
    SwingFootTrajectory,
    angular_velocity_of_rpy_rates,
    rotation_rpy,
)
from drake_walk.systems.time_cache import time_cache


class SwingFootPlanner(LeafSystem):
    """Desired pose and spatial velocity of both soles (swing arcs and planted feet),
    and the body center's heading, which follows the feet (mean of the soles' yaw).

    On terrain (footprints with height, roll or pitch: a ramp, stairs) each sole's
    rotation is R_WS = Rz(yaw) Ry(pitch) Rx(roll) and its angular velocity follows the
    three angle rates; the body center stays upright (roll and pitch 0): the legs take
    up the slope. `sole_length`, `sole_width` [m] let a swing between tilted footprints
    clear their raised corners (gait.swing); flat plans give exactly the level poses.

    .. pydrake_system::

        name: SwingFootPlanner
        output_ports:
        - left_sole_pose_desired       # RigidTransform, sole frame in world
        - left_sole_velocity_desired   # [rad/s, m/s], (omega; v) in world
        - right_sole_pose_desired
        - right_sole_velocity_desired
        - body_orientation_desired     # [rad], roll, pitch, yaw of the body center
    """

    def __init__(self, plan: FootstepPlan, step_height: float, sole_length: float = 0.0,
                 sole_width: float = 0.0):
        super().__init__()
        self._trajectories = [SwingFootTrajectory(plan, side, step_height,
                                                  sole_length=sole_length,
                                                  sole_width=sole_width)
                              for side in (Side.LEFT, Side.RIGHT)]
        # Both feet at one time come from one evaluation of their trajectories.
        self._samples = time_cache(self, lambda t: [
            trajectory.state_at(t) for trajectory in self._trajectories])
        time_only = {self._samples.ticket()}
        for side in (Side.LEFT, Side.RIGHT):
            prefix = side.name.lower()
            self.DeclareAbstractOutputPort(
                f"{prefix}_sole_pose_desired",
                lambda: AbstractValue.Make(RigidTransform()),
                lambda context, output, side=side: output.set_value(
                    sole_pose(self._samples.Eval(context)[side])),
                prerequisites_of_calc=time_only)
            self.DeclareVectorOutputPort(
                f"{prefix}_sole_velocity_desired", 6,
                lambda context, output, side=side: output.SetFromVector(
                    sole_velocity(self._samples.Eval(context)[side])),
                prerequisites_of_calc=time_only)
        self.DeclareVectorOutputPort(
            "body_orientation_desired", 3,
            lambda context, output: output.SetFromVector([0.0, 0.0, 0.5 * sum(
                state.yaw for state in self._samples.Eval(context))]),
            prerequisites_of_calc=time_only)


def sole_pose(state) -> RigidTransform:
    """The sole frame in world of a FootState (gait.swing): R_WS = Rz(yaw) Ry(pitch)
    Rx(roll), a rotation about z alone on level footprints."""
    if state.roll == 0.0 and state.pitch == 0.0:
        # The rotation about z by the yaw: RollPitchYaw(0, 0, yaw)'s matrix to the bit,
        # built directly (half the pybind11 calls).
        return RigidTransform(RotationMatrix.MakeZRotation(state.yaw), state.position)
    return RigidTransform(RotationMatrix(rotation_rpy(state.roll, state.pitch,
                                                      state.yaw)), state.position)


def sole_velocity(state) -> np.ndarray:
    """The spatial velocity (omega; v) [rad/s, m/s] in world of a FootState."""
    if state.roll == 0.0 and state.pitch == 0.0 and state.roll_rate == 0.0 \
            and state.pitch_rate == 0.0:
        return np.array([0.0, 0.0, state.yaw_rate, *state.velocity])
    omega = angular_velocity_of_rpy_rates(state.pitch, state.yaw, state.roll_rate,
                                          state.pitch_rate, state.yaw_rate)
    return np.array([*omega, *state.velocity])
