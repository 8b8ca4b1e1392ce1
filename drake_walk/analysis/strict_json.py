"""metrics.json as strict JSON: a figure that is not finite is written as null.

Python's json writes NaN and Infinity as bare words that JSON does not have (most
readers refuse them); a run whose figures are not finite says so in its metrics
(`non_finite_figures`) and the command exits 1 (drake_walk.analysis.verdict).
"""

import json
import math

import numpy as np


def non_finite_paths(value, path: str = "") -> list[str]:
    """The dotted paths (`zmp_rms_error_m[1]`) of every non-finite number in `value`."""
    if isinstance(value, dict):
        return [p for key, item in value.items()
                for p in non_finite_paths(item, f"{path}.{key}" if path else str(key))]
    if isinstance(value, (list, tuple)):
        return [p for i, item in enumerate(value)
                for p in non_finite_paths(item, f"{path}[{i}]")]
    if isinstance(value, (float, np.floating)) and not math.isfinite(value):
        return [path]
    return []


def finite_or_null(value):
    """`value` with every non-finite float replaced by None (null in JSON)."""
    if isinstance(value, dict):
        return {key: finite_or_null(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_null(item) for item in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def dumps(value) -> str:
    """Strict JSON text of `value` (indent 2, a final newline); NaN and inf -> null."""
    return json.dumps(finite_or_null(value), indent=2, allow_nan=False) + "\n"
