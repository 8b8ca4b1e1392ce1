"""What a run's log.npz must hold: the arrays, their kinds and how their shapes agree.

`drake-walk report` reads logs from disk, where they may be cut short, edited or
written by something else; `check_log` names the first array that is missing or does
not fit, so that the report fails with one line instead of deep inside a figure.
"""

import numpy as np

from drake_walk.common.errors import InputError

# name -> (kind, shape); kind: "number" (bool, int or float), "integer", "text";
# shape: a tuple of "N" (the sample count, len(t)), "M" (footprints), "K" (arm joints),
# "nq", "nv" (the robot's positions and velocities: q's and v's columns) or an int.
_COMMON = {
    "t": ("number", ("N",)),
    "q": ("number", ("N", "nq")),
    "v": ("number", ("N", "nv")),
    "position_names": ("text", ("nq",)),
    "com_desired": ("number", ("N", 3)),
    "com_measured": ("number", ("N", 3)),
    "zmp_measured": ("number", ("N", 2)),
    "model_file": ("text", ()),
    "scenario_yaml": ("text", ()),
    "sim_time_s": ("number", ()),
    "wall_time_s": ("number", ()),
}
_OPTIONAL = {
    "robot_yaml": ("text", ()),
    "planned_duration_s": ("number", ()),
    "zmp_desired_step_start": ("number", ("N", 2)),
    # A walk with arm motion (walk.arm_motion).
    "sole_wrenches": ("number", ("N", 12)),
    "hand_positions_desired": ("number", ("N", "3 per hand task")),
    "world_hand_position_desired": ("number", ("N", 3)),
}
_BY_KIND = {
    "walk": {
        "feedforward_only": ("number", ()),
        "com_estimated": ("number", ("N", 3)),
        "zmp_desired": ("number", ("N", 2)),
        "foot_normal_forces": ("number", ("N", 2)),
        "support": ("number", ("N", 1)),
        "non_sole_contacts": ("number", ("N", 1)),
        "footsteps": ("number", ("M", 4)),
        "touchdown_times": ("number", ("M-2",)),
        "planned_duration_s": ("number", ()),
    },
    "dance": {
        "compensation": ("number", ()),
        "dance_start_time": ("number", ()),
        "arm_positions_desired": ("number", ("N", "K")),
        "arm_joint_names": ("text", ("K",)),
        "arm_q_indices": ("integer", ("K",)),
    },
}


def _fits_kind(array: np.ndarray, kind: str) -> bool:
    if kind == "text":
        return array.dtype.kind == "U"
    if kind == "integer":
        return array.dtype.kind in "iu"
    return array.dtype.kind in "biuf"


def check_log(log: dict, path) -> None:
    """InputError naming `path` and the first array of `log` that is missing, of the
    wrong kind, or whose shape disagrees with the others."""
    kind = str(log["kind"])
    expected = {**_COMMON, **_BY_KIND[kind]}
    sizes = {}
    q = log.get("q")
    if q is not None and getattr(q, "ndim", 0) == 2:
        sizes["nq"] = q.shape[1]
    v = log.get("v")
    if v is not None and getattr(v, "ndim", 0) == 2:
        sizes["nv"] = v.shape[1]
    for name, spec in list(expected.items()) + list(_OPTIONAL.items()):
        if name not in log:
            if name in expected:
                raise InputError(f"'{path}' lacks the array '{name}' of a {kind} log")
            continue
        array = log[name]
        array_kind, shape = spec
        if not _fits_kind(array, array_kind):
            raise InputError(f"'{path}': '{name}' holds {array.dtype} values; a {kind} "
                             f"log holds {array_kind} values there")
        if array.ndim != len(shape):
            raise InputError(f"'{path}': '{name}' has shape {array.shape}; expected "
                             f"{len(shape)} dimension(s) ({', '.join(map(str, shape))})")
        for axis, (size, want) in enumerate(zip(array.shape, shape)):
            if want == "M-2":
                want_size = sizes.get("M", size + 2) - 2
            elif isinstance(want, str):
                want_size = sizes.setdefault(want, size)
            else:
                want_size = want
            if size != want_size:
                raise InputError(
                    f"'{path}': '{name}' has shape {array.shape}, which disagrees with "
                    f"the other arrays (axis {axis} should be {want_size} = {want})")
    for name in ("t", "q", "v", "com_measured"):
        if not np.all(np.isfinite(log[name].astype(float))):
            raise InputError(f"'{path}': '{name}' holds values that are not finite (a "
                             f"run that diverged, or a damaged log): nothing to report")
    t = log["t"].astype(float)
    if len(t) < 2:
        raise InputError(f"'{path}': {len(t)} sample(s); a run log holds at least 2")
    if not (np.all(np.isfinite(t)) and np.all(np.diff(t) > 0)):
        raise InputError(f"'{path}': the sample times 't' are not finite and "
                         f"increasing")
    if kind == "walk":
        sides = log["footsteps"][:, 0]
        if len(sides) < 2 or not np.all((sides == 0) | (sides == 1)):
            raise InputError(f"'{path}': 'footsteps' must start with the two initial "
                             f"feet and name each side 0 (left) or 1 (right)")
    else:
        indices = log["arm_q_indices"]
        if len(indices) and (indices.min() < 0 or indices.max() >= sizes["nq"]):
            raise InputError(f"'{path}': 'arm_q_indices' points outside q's "
                             f"{sizes['nq']} columns")
