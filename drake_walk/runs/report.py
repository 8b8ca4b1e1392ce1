"""`drake-walk report`: a saved run's metrics and plots recomputed from its log."""

import shutil
from pathlib import Path

from drake_walk.analysis.report import (
    COMPUTE_ERRORS,
    LOG_NAME,
    METRICS_NAME,
    compute_metrics,
    error_reason,
    load_log,
    write_report,
)
from drake_walk.common.errors import InputError
from drake_walk.runs.output_folder import atomic_output_dir


def report_folder(folder: str | Path) -> dict:
    """Redraws the plots and recomputes metrics.json of a saved run, in place."""
    folder = Path(folder)
    log = load_log(folder)
    try:
        compute_metrics(log)  # a log that reads but does not add up fails here, cleanly
    except InputError as e:
        raise InputError(f"'{folder / LOG_NAME}': {e}") from None
    except COMPUTE_ERRORS as e:
        raise InputError(f"'{folder / LOG_NAME}' is inconsistent: {error_reason(e)}"
                         ) from None
    with atomic_output_dir(folder, keeps_added_files=True) as staging:  # copied below
        for item in folder.iterdir():
            if item.name.startswith(".") or item.suffix == ".png" or (
                    item.name == METRICS_NAME):
                continue
            target = staging / item.name
            if item.is_dir():
                shutil.copytree(item, target)
            else:
                shutil.copy2(item, target)
        metrics = write_report(log, staging)
    return metrics


