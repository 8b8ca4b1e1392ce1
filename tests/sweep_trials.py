"""Trial functions for the sweep tests, importable by Dask worker processes."""

from drake_walk.studies.sweep.trial import run_trial

FRAGILE_STEP_PERIOD = 0.9


def fragile_trial(scenario: dict, feedforward_only: bool) -> dict:
    """run_trial, except that it raises for one step period (a trial that breaks)."""
    if scenario["gait"]["step_period"] == FRAGILE_STEP_PERIOD:
        raise RuntimeError(f"fragile trial: step_period {FRAGILE_STEP_PERIOD}")
    return run_trial(scenario, feedforward_only)


def push_threshold(direction_degrees: float, feedforward_only: bool) -> float:
    """The largest push [N] the stand-in robot of `fake_push_trial` survives."""
    return (100.0 if feedforward_only else 150.0) + 50.0 * (direction_degrees % 180 == 0)


def fake_push_trial(scenario: dict, feedforward_only: bool) -> dict:
    """A stand-in for run_trial that survives pushes up to push_threshold (no
    simulation: it tests the bisection, the rows and the plots in milliseconds)."""
    push = scenario["walk"]["push"]
    survived = push["force"] <= push_threshold(push["direction_degrees"],
                                               feedforward_only)
    return {"outcome": "completed" if survived else "fell", "survived": survived,
            "error": "", "steps_planned": 6, "steps_completed": 6 if survived else 3}
