"""Rotation errors: the world-frame rotation vector between two orientations."""

import math

import numpy as np
from pydrake.math import RotationMatrix


def rotation_error(R_desired: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The world-frame rotation vector taking R to R_desired (angle times axis)."""
    aa = RotationMatrix(R_desired @ R.T).ToAngleAxis()
    return aa.angle() * aa.axis()


def rotation_error_fast(R_desired: np.ndarray, R: np.ndarray) -> np.ndarray:
    """`rotation_error` by the explicit formula, for the errors the resolver feeds back.

    With E = R_desired R^T, its skew part gives 2 sin(theta) axis and its trace
    1 + 2 cos(theta); theta = atan2(sin, cos) is accurate at every angle up to pi / 2.
    Beyond it (never reached by the resolver's small feedback errors) Drake decides.
    """
    E = R_desired @ R.T
    (e00, e01, e02), (e10, e11, e12), (e20, e21, e22) = E.tolist()
    cos_theta = 0.5 * (e00 + e11 + e22 - 1.0)
    x, y, z = 0.5 * (e21 - e12), 0.5 * (e02 - e20), 0.5 * (e10 - e01)  # sin(theta) axis
    if cos_theta <= 0.0:
        return rotation_error(R_desired, R)
    sin_theta = math.sqrt(x * x + y * y + z * z)
    scale = math.atan2(sin_theta, cos_theta) / sin_theta if sin_theta > 0.0 else 1.0
    return np.array([scale * x, scale * y, scale * z])
