"""What a fall is, judged in one place for walk, dance and steer.

A robot has fallen when, from the plant's true state and contact results:
- a body other than the soles touches the ground; or
- its CoM has dropped below its reference height (the planned CoM height, or the
  height it stood at) by more than FALL_COM_DROP_SHARE of its leg length, measured
  above the ground under it; or
- its body center has tilted more than FALL_TILT from upright.

A squat, however deep the knees bend, is not a fall while the CoM holds its height;
the body center's height alone says nothing (to hold the CoM while the arms rise, the
legs lower the body center). Pure functions over arrays: the simulator's monitor and the
metrics of a saved log call the same ones.
"""

import math
from dataclasses import dataclass

import numpy as np

# A CoM this share of the leg length below its reference is no longer standing: a
# quarter leg is 17 cm on the bundled humanoid, where a walk's CoM moves by a few
# millimetres and a deliberate squat of the method by none.
FALL_COM_DROP_SHARE = 0.25
FALL_TILT = math.radians(30.0)  # [rad]: walking tilts the body center by a few degrees


@dataclass(frozen=True)
class Fall:
    """The first criterion that fired: its name, the value it saw, its limit, when."""

    criterion: str  # "non-sole contact", "CoM drop", "body tilt"
    value: float  # contacts, [m] or [rad]
    limit: float
    time: float  # [s]

    def describe(self) -> str:
        if self.criterion == "non-sole contact":
            return f"a body other than the soles touched the ground at t = {self.time:.2f} s"
        if self.criterion == "CoM drop":
            return (f"the CoM dropped {100 * self.value:.1f} cm below its reference at "
                    f"t = {self.time:.2f} s (limit {100 * self.limit:.1f} cm, "
                    f"{FALL_COM_DROP_SHARE:g} of the leg)")
        return (f"the body center tilted {math.degrees(self.value):.0f} degrees at "
                f"t = {self.time:.2f} s (limit {math.degrees(self.limit):.0f})")

    def as_dict(self) -> dict:
        return dict(criterion=self.criterion, value=self.value, limit=self.limit,
                    time_s=self.time, description=self.describe())


def body_tilt(quaternion_wxyz: np.ndarray) -> np.ndarray:
    """The angle [rad] between a body's z axis and the world's, from its unit
    quaternion(s) (w, x, y, z), (..., 4): cos = 1 - 2 (x^2 + y^2)."""
    q = np.asarray(quaternion_wxyz, dtype=float)
    norm2 = np.sum(q**2, axis=-1)
    cosine = 1.0 - 2.0 * (q[..., 1]**2 + q[..., 2]**2) / norm2
    return np.arccos(np.clip(cosine, -1.0, 1.0))


def first_fall(t: np.ndarray, com_drop: np.ndarray, tilt: np.ndarray,
               non_sole_contacts: np.ndarray | None, leg_length: float) -> Fall | None:
    """The earliest fall over samples at times `t` [s], or None: `com_drop` [m] is the
    reference CoM height less the CoM's (both above the ground under it), `tilt` [rad]
    the body center's, `non_sole_contacts` the count of contacts on other bodies (None
    where it was not recorded). At one instant, the criteria are judged in the order
    contact, CoM drop, tilt."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    drop_limit = FALL_COM_DROP_SHARE * leg_length
    checks = [("CoM drop", np.asarray(com_drop, dtype=float), drop_limit),
              ("body tilt", np.asarray(tilt, dtype=float), FALL_TILT)]
    if non_sole_contacts is not None:
        checks.insert(0, ("non-sole contact",
                          np.asarray(non_sole_contacts, dtype=float), 0.0))
    first = None
    for criterion, values, limit in checks:
        over = np.flatnonzero(values > limit)
        if len(over) and (first is None or over[0] < first[0]):
            first = (over[0], criterion, float(values[over[0]]), limit)
    if first is None:
        return None
    index, criterion, value, limit = first
    return Fall(criterion=criterion, value=value, limit=limit, time=float(t[index]))


def run_fall(t: np.ndarray, com: np.ndarray, reference_height: np.ndarray,
             ground_under_com: np.ndarray, body_quaternion: np.ndarray,
             non_sole_contacts: np.ndarray | None, leg_length: float,
             stopped_early: bool) -> dict:
    """A run's fall figures from its samples: `com` (N, 3) [m] from the true state, the
    reference CoM height (N,) [m] above the ground, the ground's height under the CoM
    (N,), the body center's quaternions (N, 4). `fell` is true at a fall, or when the
    simulator's monitor (which judges more often than the log samples) stopped the run
    early; `fall` says which criterion fired, with its value and limit."""
    drop = np.asarray(reference_height) - (com[:, 2] - np.asarray(ground_under_com))
    tilt = body_tilt(body_quaternion)
    fall = first_fall(t, drop, tilt, non_sole_contacts, leg_length)
    if fall is None and stopped_early:
        description = ("the simulator's fall monitor stopped the run at "
                       f"t = {float(t[-1]):.2f} s")
        verdict = dict(criterion="stopped early", description=description)
    else:
        verdict = fall.as_dict() if fall is not None else None
    return {"fell": bool(fall is not None or stopped_early), "fall": verdict,
            "com_max_drop_m": float(np.max(drop)),
            "body_center_max_tilt_rad": float(np.max(tilt)),
            "fall_com_drop_limit_m": FALL_COM_DROP_SHARE * leg_length}
