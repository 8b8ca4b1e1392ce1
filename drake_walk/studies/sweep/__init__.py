"""Campaigns: many walks over axes of scenario fields, run on Dask distributed."""

from drake_walk.studies.sweep.campaign import (
    Axis,
    Bisection,
    Campaign,
    Trial,
    expand_trials,
    load_campaign,
    trial_id,
)
from drake_walk.studies.sweep.run import run_sweep
from drake_walk.studies.sweep.trial import OUTCOMES, run_trial

__all__ = [
    "OUTCOMES",
    "Axis",
    "Bisection",
    "Campaign",
    "Trial",
    "expand_trials",
    "load_campaign",
    "run_sweep",
    "run_trial",
    "trial_id",
]
