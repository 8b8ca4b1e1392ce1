"""Closed-loop kinematics, per control tick: a task's pose error fed back into its
velocity, and the floating base put back under the planted sole (NOTES.md: integrated
joint velocities drift; feeding the task errors back keeps them on their targets).

Shared by the walking diagram's KinematicResolver and the plain loop that resolves a
whole plan (`drake_walk.planning.resolved_plan`), so that both compute the same tick.
"""

import numpy as np

from drake_walk.kinematics.rotations import rotation_error_fast


def feedback_twist(out: np.ndarray, v_desired, omega_desired, p_desired, R_desired,
                   p: np.ndarray, R: np.ndarray, k_position: float,
                   k_orientation: float) -> np.ndarray:
    """Writes [v; omega] (world frame) into `out` (6,) and returns it: the desired
    linear and angular velocity plus the position error times k_position [1/s] and the
    rotation error (`rotation_error_fast`) times k_orientation [1/s]."""
    out[:3] = v_desired + k_position * (p_desired - p)
    out[3:] = omega_desired + k_orientation * rotation_error_fast(R_desired, R)
    return out


def anchor_floating_base(plant, context, q: np.ndarray, sole_frame, body_frame,
                         body_center, anchor) -> np.ndarray:
    """q with its floating base moved so that `sole_frame` sits at `anchor`
    (RigidTransform, world); `context` is left at the result.

    The integrated q moves the planted sole by O(dt^2) per tick; this puts it back
    exactly, with one forward kinematics at the new q (the sole-to-body transform
    depends on the new leg joints), about 4 us.
    """
    plant.SetPositions(context, q)
    X_SP = plant.CalcRelativeTransform(context, sole_frame, body_frame)
    plant.SetFreeBodyPose(context, body_center, anchor @ X_SP)
    return plant.GetPositions(context)
