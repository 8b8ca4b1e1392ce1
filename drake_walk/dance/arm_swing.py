"""Counter-phase arm swing, as math: each hand leads by a gain times the opposite
foot's lead.

While the left leg swings forward its angular momentum about the vertical axis is
m y v_x < 0 (y > 0, v_x > 0); the left hand moving back (and the right one forward)
has the opposite sign, so the support sole's free moment (the yaw torque the ground
must give to keep the sole from turning) shrinks. The lead of the left foot over the
right, d = h . (p_left - p_right) along the walk's heading h, swings from -L to +L
each step (L the step length): the left hand's fore-aft offset is -gain d, the
right's +gain d. Pure functions; the source system is drake_walk.systems.ArmMotionSource.
"""

import math

import numpy as np


def heading(yaw: float) -> np.ndarray:
    """The unit vector (2) of the walk's heading in the ground plane, from its yaw."""
    return np.array([math.cos(yaw), math.sin(yaw)])


def foot_lead(left_position, right_position, left_velocity, right_velocity,
              yaw: float) -> tuple[float, float]:
    """(d [m], d' [m/s]): how far the left sole is ahead of the right along the
    heading `yaw` [rad], and its rate, from the soles' world positions and linear
    velocities (3 or 2 each; x and y are read). The heading's own rate is left out:
    it changes at most a few degrees a step."""
    h = heading(yaw)
    lead = float(h @ (np.asarray(left_position)[:2] - np.asarray(right_position)[:2]))
    rate = float(h @ (np.asarray(left_velocity)[:2] - np.asarray(right_velocity)[:2]))
    return lead, rate


def swing_offsets(lead: float, lead_rate: float, gain: float, arm_sides
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Each hand's fore-aft offset [m] and its rate [m/s] along the body's x, for the
    arms on `arm_sides` (+1 an arm on the left, -1 on the right): -side gain d."""
    sides = np.asarray(arm_sides, dtype=float)
    return -sides * gain * lead, -sides * gain * lead_rate
