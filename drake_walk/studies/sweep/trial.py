"""One trial: a walk without replay, reduced to one row of figures.

`run_trial` is what the Dask workers call: a whole-scenario mapping in, a flat dict of
scalars out (no arrays pass back through the scheduler). It never raises: a trial whose
walk raises is a row with outcome 'error' and the error's text.
"""

import os
import socket
import time
import traceback

import numpy as np

# Outcomes, from worst: the trial could not run; a body other than a sole touched the
# ground; the robot fell; a footstep landed off its footprint; every footstep landed.
OUTCOMES = ("error", "non_sole_contact", "fell", "missed_footstep", "completed")


def outcome_of(metrics: dict) -> str:
    if metrics["non_sole_ground_contact"]:
        return "non_sole_contact"
    if metrics["fell"]:
        return "fell"
    if metrics["steps_completed"] < metrics["steps_planned"]:
        return "missed_footstep"
    return "completed"


def _flatten(metrics: dict) -> dict:
    """Scalars as they are; (x, y) lists as name_x, name_y columns."""
    row = {}
    for name, value in metrics.items():
        if isinstance(value, (list, tuple)):
            base = name[:-2] if name.endswith("_m") else name
            unit = "_m" if name.endswith("_m") else ""
            for axis, item in zip("xyz", value):
                row[f"{base}_{axis}{unit}"] = None if item is None else float(item)
        elif isinstance(value, (bool, int, float, str)) or value is None:
            row[name] = value
    return row


def walk_row(scenario, feedforward_only: bool) -> dict:
    """Simulates the scenario's walk (no replay, no files) and returns its metrics."""
    from drake_walk.analysis.walk_metrics import walk_metrics
    from drake_walk.builders.simulation import simulate
    from drake_walk.builders.steered_walk import commanded_log
    from drake_walk.builders.walk import build_walk_diagram
    from drake_walk.builders.fall_monitor import fall_monitor
    from drake_walk.runs.preflight import check_runnable
    from drake_walk.runs.walk import walk_log

    # What `drake-walk walk` refuses (the robot's checks, a rise beyond its legs) is
    # an error row, never a simulated fall.
    check_runnable(scenario, "walk")
    walk = build_walk_diagram(scenario, feedforward_only=feedforward_only, stepped=True)
    run = simulate(walk.diagram, walk.plant, walk.initial_q, walk.duration, scenario,
                   walk.loggers, monitor=fall_monitor(walk), setup=walk.setup)
    log = walk_log(walk, run, scenario, feedforward_only)
    if walk.commanded is not None:
        # The landings the online planner decided, as `drake-walk walk` logs them
        # (walk.footsteps is only the standing plan it started from).
        log.update(commanded_log(run, walk.footsteps))
    metrics = walk_metrics(log, walk.robot.description)
    com = log["com_measured"]
    estimated = log["com_estimated"]
    # Against the plan's end (the final feet's midpoint), also for a walk cut short;
    # a steered walk's is between the last two landings it decided.
    planned_end = (np.asarray(walk.footsteps.final_midpoint())[:2]
                   if walk.commanded is None else log["footsteps"][-2:, 1:3].mean(axis=0))
    metrics["final_position_error_m"] = float(np.linalg.norm(com[-1, :2] - planned_end))
    metrics["com_estimate_final_error_m"] = float(np.linalg.norm(
        estimated[-1, :2] - com[-1, :2]))
    metrics["sim_time_s"] = float(run.sim_time_s)
    metrics["planned_duration_s"] = float(walk.duration)
    metrics["real_time_factor"] = run.real_time_factor
    return metrics


def run_trial(scenario_data: dict, feedforward_only: bool) -> dict:
    """One row: the walk's metrics and its outcome, or the error it raised."""
    from drake_walk.studies.sweep.campaign import scenario_from_mapping

    start, cpu_start = time.perf_counter(), time.process_time()
    row = {"outcome": "error", "error": "", "survived": False}
    try:
        scenario = scenario_from_mapping(scenario_data)
        metrics = walk_row(scenario, feedforward_only)
        row.update(_flatten(metrics))
        row["outcome"] = outcome_of(metrics)
        row["survived"] = row["outcome"] == "completed"
    except Exception as e:  # a trial's failure is data, not the end of a campaign
        last = traceback.extract_tb(e.__traceback__)[-1:]
        where = f" (at {last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno})" if (
            last) else ""
        row["error"] = f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}" \
                       f"{where}"
    row["trial_wall_time_s"] = time.perf_counter() - start
    # CPU time of the worker process: on a shared machine, wall / CPU is the share of
    # a core the trial got.
    row["trial_cpu_time_s"] = time.process_time() - cpu_start
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return row
