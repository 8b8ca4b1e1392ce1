"""Trial functions for the sweep tests, importable by Dask worker processes."""

from drake_walk.sweep.trial import run_trial

FRAGILE_STEP_PERIOD = 0.9


def fragile_trial(scenario: dict, feedforward_only: bool) -> dict:
    """run_trial, except that it raises for one step period (a trial that breaks)."""
    if scenario["gait"]["step_period"] == FRAGILE_STEP_PERIOD:
        raise RuntimeError(f"fragile trial: step_period {FRAGILE_STEP_PERIOD}")
    return run_trial(scenario, feedforward_only)
