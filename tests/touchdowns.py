"""When a walk's swing feet really land, from its log (the tests of the compliant ground)."""

import numpy as np

LOADED = 20.0  # [N], a sole carrying this much has landed


def touchdown_lags(log) -> np.ndarray:
    """The time [s] from each planned touchdown to the swing sole's first LOADED N
    (negative: early), at the log's resolution."""
    t, forces = log["t"], log["foot_normal_forces"]
    support = np.round(log["support"][:, 0]).astype(int)
    lags = []
    for touchdown in log["touchdown_times"]:
        before = np.searchsorted(t, touchdown - 0.2)
        swing = 1 if support[before] == 1 else 0  # left support: the right foot swings
        loaded = np.flatnonzero(forces[before:, swing] >= LOADED)
        lags.append(t[before + loaded[0]] - touchdown)
    return np.array(lags)
