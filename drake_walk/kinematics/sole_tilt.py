"""A stance sole's tilt on compliant ground, and the swing target that allows for it.

The resolver's rigid model plants its base sole flat at its anchor. On the compliant
contact of a real robot (or of the point-contact plant) the loaded sole rolls and
pitches by a few milliradians whenever its centre of pressure is off its centre
(2-6 mrad on G1's 5 cm wide sole), and everything the model commands moves
with it: a swing foot 0.16 m to the side lands ~1 mm lower than planned, so it
touches the ground tens of milliseconds early. An IMU (the body orientation against
gravity) composed with the joint encoders gives the sole's actual normal; these plain
functions turn it into a tilt and move the model's targets so that the real foot goes
where it was planned. Tilt only: yaw (which an IMU does not hold without drift) is left
to the anchor.
"""

import math

import numpy as np

from drake_walk.kinematics.rotations import rotation_error

# What a base sole's measured tilt is taken against when a swing target allows for it:
# the planned flat sole, or the sole's own tilt at the start of its single support (the
# ground's). See drake_walk.systems.KinematicResolver.
SOLE_TILT_REFERENCES = ("anchor", "liftoff")


def tilt_vector(R_anchor: np.ndarray, up_in_sole: np.ndarray) -> np.ndarray:
    """The base sole's tilt [rad]: the rotation vector (world frame, angle times axis)
    of the smallest rotation by which the real sole is turned from its anchor R_anchor.

    `up_in_sole` is the world's up direction in the measured sole frame, what an IMU
    (gravity in the body frame) and the joint encoders (body to sole) tell without any
    yaw: the row R_WS[2, :] of the measured sole orientation. The real sole is
    R_tilt R_anchor with R_tilt the smallest rotation taking R_anchor up_in_sole to up.
    """
    v = np.asarray(R_anchor) @ np.asarray(up_in_sole, dtype=float)
    # axis = v x e_z = (v_y, -v_x, 0), in Python floats (np.cross and norm cost ten
    # times the arithmetic on a 3-vector, and this runs every control tick).
    v_x, v_y, v_z = v.tolist()
    sin_angle = math.sqrt(v_y * v_y + v_x * v_x)
    if sin_angle < 1e-15:
        return np.zeros(3)
    scale = math.atan2(sin_angle, v_z) / sin_angle
    return np.array([v_y * scale, -v_x * scale, 0.0])


def rotation_from_vector(theta: np.ndarray) -> np.ndarray:
    """The rotation matrix of a rotation vector (Rodrigues' formula)."""
    t_x, t_y, t_z = np.asarray(theta, dtype=float).tolist()
    angle = math.sqrt(t_x * t_x + t_y * t_y + t_z * t_z)
    if angle < 1e-15:
        return np.eye(3)
    # I + sin K + (1 - cos) K^2 with K = [k x], written out in Python floats (the
    # estimator and the resolver call it every control tick).
    kx, ky, kz = t_x / angle, t_y / angle, t_z / angle
    s, c = math.sin(angle), 1.0 - math.cos(angle)
    xx, yy, zz = kx * kx, ky * ky, kz * kz
    xy, xz, yz = kx * ky, kx * kz, ky * kz
    return np.array([
        [1.0 + c * (-zz - yy), s * -kz + c * xy, s * ky + c * xz],
        [s * kz + c * xy, 1.0 + c * (-zz - xx), s * -kx + c * yz],
        [s * -ky + c * xz, s * kx + c * yz, 1.0 + c * (-yy - xx)]])


def relative_tilt(theta: np.ndarray, theta_reference: np.ndarray) -> np.ndarray:
    """The rotation vector [rad] of R(theta) R(theta_reference)^T: how far a sole
    tilted by `theta` is turned beyond a reference tilt (e.g. the ground's), in world."""
    return rotation_error(rotation_from_vector(theta),
                          rotation_from_vector(theta_reference))


def composed_tilt(theta: np.ndarray, theta_first: np.ndarray) -> np.ndarray:
    """The rotation vector [rad] of R(theta) R(theta_first): the tilt theta beyond
    theta_first (the inverse of relative_tilt)."""
    R = rotation_from_vector(theta) @ rotation_from_vector(theta_first)
    return rotation_error(R, np.eye(3))


def target_for_tilted_base(X_desired: np.ndarray, theta: np.ndarray,
                           pivot: np.ndarray, ground_theta=None) -> np.ndarray:
    """The pose (3 x 4 [R | p], world) the rigid model must give a limb so that the real
    limb reaches X_desired while the real base sole is the model's tilted by `theta`
    about `pivot` (the base sole's anchor): X_desired rotated by -theta about pivot.

    With `ground_theta` [rad] (the ground's own tilt under the base sole, a rotation
    vector in world) the real limb reaches X_desired carried onto that ground, turned
    by ground_theta about the pivot: the model's target is then X_desired rotated by
    R(theta)^T R(ground_theta) about pivot, and only the base sole's tilt relative to
    the ground moves it (a plane slope the robot stands on moves it not at all)."""
    R_back = rotation_from_vector(theta).T
    if ground_theta is not None:
        R_back = R_back @ rotation_from_vector(ground_theta)
    X = np.empty((3, 4))
    X[:, :3] = R_back @ X_desired[:, :3]
    X[:, 3] = pivot + R_back @ (X_desired[:, 3] - pivot)
    return X


def held_tilt(tilt_at_touchdown: np.ndarray, base_share: float,
              base_share_at_touchdown: float) -> np.ndarray:
    """The base sole's tilt [rad] assumed in a double support: the tilt it had when the
    other foot touched down, shrinking with the base sole's planned share of the weight
    (the tilt of a compliant contact is proportional to its load at a given centre of
    pressure). The measured tilt is not used there: with both feet down, moving the
    other sole's target with it would shift load that tilts the base sole further."""
    if base_share_at_touchdown <= 0.0:
        return np.zeros(3)
    scale = min(max(base_share / base_share_at_touchdown, 0.0), 1.0)
    return np.asarray(tilt_at_touchdown, dtype=float) * scale
