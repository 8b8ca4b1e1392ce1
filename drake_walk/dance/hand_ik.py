"""Differential inverse kinematics of one arm toward a hand pose, as math.

A hand task in the body center's frame depends on the arm's joints only, so it is
solved in the arm's joint space: qdot = J^+ (v* + K e) + (I - J^+ J) k_n (q_n - q),
with J the hand's Jacobian in the body frame (the rows the task constrains), e the
hand's pose error, J^+ the damped pseudo-inverse (drake_walk.kinematics.com_jacobian)
and the null-space term pulling a redundant arm to its nominal posture q_n.
"""

import numpy as np

from drake_walk.kinematics.com_jacobian import damped_inverse


def pose_error(R_desired: np.ndarray, p_desired: np.ndarray, R: np.ndarray,
               p: np.ndarray) -> np.ndarray:
    """The pose error (6) [v; omega] order: p* - p, and the rotation vector of
    R* R^T (small-angle form: half the vee of R* R^T - R R*^T)."""
    E = R_desired @ R.T
    rotation = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    return np.concatenate([np.asarray(p_desired) - np.asarray(p), rotation])


def arm_rates(jacobian: np.ndarray, velocity: np.ndarray, error: np.ndarray,
              gain: float, q: np.ndarray, q_nominal: np.ndarray,
              null_gain: float) -> tuple[np.ndarray, float]:
    """(qdot (n), lambda): the joint rates that move the hand at `velocity` and close
    `error` at `gain` [1/s] (both over the rows of `jacobian`, k x n), with the null
    space pulling q to q_nominal at `null_gain` [1/s]."""
    inverse, damping = damped_inverse(jacobian)
    pull = null_gain * (np.asarray(q_nominal) - np.asarray(q))
    null_term = pull - inverse @ (jacobian @ pull)
    return inverse @ (np.asarray(velocity) + gain * np.asarray(error)) + null_term, damping


def manipulability(jacobian: np.ndarray) -> float:
    """Yoshikawa's manipulability sqrt(det(J J^T)) of a k x n Jacobian (n >= k): 0 at a
    singular posture."""
    return float(np.sqrt(max(np.linalg.det(jacobian @ jacobian.T), 0.0)))
