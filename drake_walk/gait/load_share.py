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
    axis = left - right
    length_squared = float(axis @ axis)
    if length_squared == 0.0:
        return 0.5
    return float(np.clip((zmp - right) @ axis / length_squared, 0.0, 1.0))
