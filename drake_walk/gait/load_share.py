"""How the desired ZMP shares the robot's weight between its soles (plain math)."""

import numpy as np

from drake_walk.gait.footsteps import SupportPhase


def load_share_left(zmp: np.ndarray, left: np.ndarray, right: np.ndarray,
                    support: int) -> float:
    """The left sole's share of the weight: 1 or 0 in single support; in double
    support where the ZMP projects on the segment from the right to the left sole (the
    sole positions are read in double support only)."""
    if support == SupportPhase.LEFT:
        return 1.0
    if support == SupportPhase.RIGHT:
        return 0.0
    # Python floats: numpy's per-call overhead (np.clip above all) on 2-vectors cost
    # more than the arithmetic.
    (zx, zy), (lx, ly), (rx, ry) = (np.asarray(v, dtype=float).tolist()
                                    for v in (zmp, left, right))
    ax, ay = lx - rx, ly - ry
    length_squared = ax * ax + ay * ay
    if length_squared == 0.0:
        return 0.5
    return min(max(((zx - rx) * ax + (zy - ry) * ay) / length_squared, 0.0), 1.0)
