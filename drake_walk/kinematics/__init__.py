"""Kinematics: the paper's Sec. IV math, the CoM Jacobian with embedded motion.

- `com_jacobian`: Eq. (14)-(27) as plain functions over a kinematics snapshot
  (`body_kinematics`): `resolve` (the whole-body velocity from a CoM velocity, the body
  center's angular velocity and each embedded limb motion, `LimbVelocity` or
  `JointVelocity`), `com_jacobian_with_embedded_motion`, `com_velocity_whole_body`,
  and the damped least-squares solves near singularities (`damped_inverse`,
  `damped_solve`); a redundant limb (a 7-DOF arm) with an end-point motion is
  resolved by the damped pseudo-inverse plus a null-space pull
  (`redundant_limb_solve`, `LimbVelocity.null_space_velocity`).
- `planted_leg`: `PlantedLegResolver`, the per-tick fast path for a planted base leg,
  held to `resolve` at 1e-12 by tests.
- `rotations`: `rotation_error` (world-frame rotation vectors).
- `resolver_gains`: `ResolverGains`, the closed-loop kinematics gains (a scenario
  section).
- `task_feedback`: one tick of closed-loop kinematics, shared by the resolver system
  and the plan's open-loop resolution (`feedback_twist`, `anchor_floating_base`).
- `sole_tilt`: a stance sole's tilt from the IMU and the swing target that allows for
  it (`tilt_vector`, `target_for_tilted_base`, `held_tilt`).
- `multibody_zmp`: the flat-ground ZMP of a sampled whole-body motion from Drake's
  spatial momentum (`multibody_zmp_of_states`, `momentum_samples`,
  `zmp_from_momentum`, `velocities_from_positions`, `error_statistics`).
"""

from drake_walk.kinematics.com_jacobian import (
    BodyKinematics,
    JointVelocity,
    LimbKinematics,
    LimbVelocity,
    Resolution,
    body_kinematics,
    com_jacobian_with_embedded_motion,
    com_velocity_whole_body,
    damped_inverse,
    damped_solve,
    redundant_limb_solve,
    resolve,
)
from drake_walk.kinematics.multibody_zmp import (
    MomentumSamples,
    error_statistics,
    momentum_samples,
    multibody_zmp_of_states,
    piecewise_gradient,
    velocities_from_positions,
    zmp_from_momentum,
)
from drake_walk.kinematics.planted_leg import PlantedLegResolver
from drake_walk.kinematics.resolver_gains import ResolverGains
from drake_walk.kinematics.rotations import rotation_error, rotation_error_fast

__all__ = [
    "BodyKinematics", "JointVelocity", "LimbKinematics", "LimbVelocity", "Resolution",
    "body_kinematics", "com_jacobian_with_embedded_motion", "com_velocity_whole_body",
    "damped_inverse", "damped_solve", "redundant_limb_solve", "resolve",
    "PlantedLegResolver", "ResolverGains", "rotation_error", "rotation_error_fast",
    "MomentumSamples", "error_statistics", "momentum_samples", "multibody_zmp_of_states",
    "piecewise_gradient", "velocities_from_positions", "zmp_from_momentum",
]
