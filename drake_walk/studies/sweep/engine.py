"""Running a campaign on Dask distributed: a LocalCluster, or an existing scheduler.

Each grid point is a cell that asks for trials: one trial (a plain grid), or a
sequence of them (a bisection, each probe chosen from the rows before it). The driver
submits a cell's next trial as soon as it is known, writes each row into the store as
its trial finishes, and skips every trial the store already holds (a rerun after a
kill runs only what is missing). Workers run `run_trial` (a scenario mapping in, a row
of scalars out); a worker killed mid-trial makes the scheduler run that trial again
elsewhere (up to Dask's `distributed.scheduler.allowed-failures`), after which the row
is an error naming the lost workers, never the end of the campaign.
"""

import json
import logging
import math
import os
import sys
import time
from dataclasses import dataclass, field

from drake_walk.common.errors import InputError
from drake_walk.studies.sweep.campaign import (
    FEEDFORWARD_ONLY,
    Bisection,
    LoadedCampaign,
    Trial,
    expand_trials,
    with_value,
)
from drake_walk.studies.sweep.store import TrialStore
from drake_walk.studies.sweep.trial import run_trial

# A scheduler that does not answer within this is refused as unreachable.
SCHEDULER_TIMEOUT_S = 5.0


class SweepInterrupted(RuntimeError):
    """The cluster went away mid-campaign (the finished trials are kept)."""


class GridCell:
    """One grid point: one trial."""

    def __init__(self, trial: Trial):
        self.trial = trial
        self.row = None

    def next_trial(self):
        return None if self.row is not None else self.trial

    def record(self, trial: Trial, row: dict) -> None:
        self.row = row

    def trials_left(self) -> int:
        return 0 if self.row is not None else 1


class BisectionCell:
    """One grid point: the largest value of the bisected field that is survived."""

    def __init__(self, trial: Trial, bisect: Bisection):
        self.base = trial
        self.bisect = bisect
        self.low, self.high = bisect.low, bisect.high
        self.high_tried = False
        self.censored = False  # survived even `high`
        self.probes = []  # (value, survived, outcome)

    @property
    def done(self) -> bool:
        return self.censored or (self.high_tried
                                 and self.high - self.low <= self.bisect.tolerance)

    def _probe_value(self) -> float:
        return self.bisect.high if not self.high_tried else (self.low + self.high) / 2

    def next_trial(self):
        if self.done:
            return None
        return with_value(self.base, self.bisect.field, self._probe_value())

    def record(self, trial: Trial, row: dict) -> None:
        value = self._probe_value()
        survived = bool(row.get("survived", False))
        self.probes.append((value, survived, row.get("outcome")))
        if not self.high_tried:
            self.high_tried = True
            self.censored = survived
            return
        if survived:
            self.low = value
        else:
            self.high = value

    def trials_left(self) -> int:
        if self.done:
            return 0
        span = self.bisect.high - self.bisect.low if not self.high_tried else (
            self.high - self.low)
        return (0 if self.high_tried else 1) + max(
            0, math.ceil(math.log2(span / self.bisect.tolerance)))

    def result(self) -> dict:
        return {**self.base.parameters,
                f"largest_survived.{self.bisect.field}": self.low if not self.censored
                else self.bisect.high,
                "censored_at_high": self.censored,
                "first_failure": self.high if not self.censored else None,
                "probes": len(self.probes),
                "probe_values": json.dumps([p[0] for p in self.probes]),
                "probe_outcomes": json.dumps([p[2] for p in self.probes])}


def make_cells(loaded: LoadedCampaign) -> list:
    trials = expand_trials(loaded)
    bisect = loaded.campaign.bisect
    if bisect is None:
        return [GridCell(t) for t in trials]
    return [BisectionCell(t, bisect) for t in trials]


def default_worker_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def connect(workers: int | None, scheduler: str | None):
    """A Dask client: on `scheduler` (InputError within SCHEDULER_TIMEOUT_S if it does
    not answer), or on a new LocalCluster of `workers` one-thread processes."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            with dask.config.set({"distributed.comm.timeouts.connect":
                                  f"{SCHEDULER_TIMEOUT_S}s"}):
                return Client(scheduler, timeout=SCHEDULER_TIMEOUT_S), None
        except (OSError, TimeoutError, ValueError) as e:
            raise InputError(f"--scheduler {scheduler!r}: no Dask scheduler answered "
                             f"within {SCHEDULER_TIMEOUT_S:g} s "
                             f"({type(e).__name__}); give tcp://HOST:PORT of a running "
                             f"'dask scheduler'") from None
    cluster = LocalCluster(n_workers=workers or default_worker_count(),
                           threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=logging.ERROR)
    return Client(cluster), cluster


@dataclass
class SweepStats:
    trials_total: int = 0
    trials_reused: int = 0
    trials_run: int = 0
    trials_failed: int = 0  # did not survive (fell, non-sole contact, missed step)
    trials_errored: int = 0
    wall_time_s: float = 0.0
    workers: int = 0
    dashboard: str = ""
    rows: dict = field(default_factory=dict)  # trial id -> row, this campaign's


class Progress:
    """One line on a terminal, rewritten in place: trials done, failed, errors and the
    time left. Piped or redirected there is none (the command's closing line and the
    sweep folder's report say how it went)."""

    def __init__(self, stream=sys.stderr, period_s: float = 0.5):
        self.stream = stream
        self.tty = stream.isatty()
        self.period = period_s
        self.last = -math.inf

    def show(self, done, failed, errors, left, elapsed, run, final=False):
        now = time.perf_counter()
        if not self.tty or (not final and now - self.last < self.period):
            return
        self.last = now
        if run and left:
            seconds = elapsed / run * left
            eta = f"~{int(seconds // 60)} min {int(seconds % 60):02d} s left"
        else:
            eta = "done" if not left else "time left: after the first trial"
        line = (f"sweep: {done}/{done + left} trials done, {failed} failed, "
                f"{errors} errors; {eta}")
        self.stream.write(f"\r{line}\x1b[K" + ("\n" if final else ""))
        self.stream.flush()


def run_cells(cells: list, store: TrialStore, client, stats: SweepStats,
              trial_function=run_trial, progress: Progress | None = None) -> None:
    """Runs every cell to its end on `client`, writing each finished row to `store`."""
    from distributed import as_completed

    finished = store.finished()
    waiting = {}  # trial id -> [(cell, trial)]
    submitted = {}  # future key -> trial
    futures = as_completed()
    start = time.perf_counter()
    ran_here = set()

    def row_for(trial: Trial, result: dict) -> dict:
        return {"trial_id": trial.trial_id, **trial.parameters,
                FEEDFORWARD_ONLY: trial.feedforward_only, **result,
                "scenario_json": json.dumps(trial.scenario, sort_keys=True)}

    def count(row):
        if row.get("outcome") == "error":
            stats.trials_errored += 1
        elif not bool(row.get("survived")):
            stats.trials_failed += 1

    def advance(cell):
        while True:
            trial = cell.next_trial()
            if trial is None:
                return
            tid = trial.trial_id
            if tid in finished:
                if tid not in stats.rows:
                    stats.trials_reused += 1
                    stats.rows[tid] = finished[tid]
                    count(finished[tid])
                cell.record(trial, finished[tid])
                continue
            if tid not in waiting:
                waiting[tid] = []
                future = client.submit(trial_function, trial.scenario,
                                       trial.feedforward_only, key=f"trial-{tid}",
                                       pure=False, retries=1)
                submitted[future.key] = trial
                futures.add(future)
            waiting[tid].append((cell, trial))
            return

    def left():
        return sum(cell.trials_left() for cell in cells)

    for cell in cells:
        advance(cell)
    progress = progress or Progress()
    progress.show(len(stats.rows), stats.trials_failed, stats.trials_errored, left(),
                  0.0, 0, final=True)
    for future in futures:
        trial = submitted.pop(future.key)
        if future.status == "error":
            # The trial raised (past its retries) or killed worker after worker
            # (KilledWorker): that is the trial's row.
            e = future.exception()
            result = {"outcome": "error", "survived": False,
                      "error": f"{type(e).__name__}: {str(e).splitlines()[0][:300]}"}
        elif future.status != "finished":
            # Cancelled or lost: the scheduler went away. Not the trial's fault, so no
            # row: a rerun runs it.
            raise SweepInterrupted(
                f"the Dask scheduler went away ({future.status}); the "
                f"{len(stats.rows)} finished trials are kept: run the same command "
                f"again to finish")
        else:
            result = future.result()
        future.release()
        row = row_for(trial, result)
        tid = trial.trial_id
        store.write(tid, row)
        finished[tid] = row
        stats.rows[tid] = row
        ran_here.add(tid)
        stats.trials_run += 1
        count(row)
        for cell, _ in waiting.pop(tid, []):
            cell.record(trial, row)
            advance(cell)
        progress.show(len(stats.rows), stats.trials_failed, stats.trials_errored,
                      left(), time.perf_counter() - start, stats.trials_run)
    stats.trials_total = len(stats.rows)
    progress.show(len(stats.rows), stats.trials_failed, stats.trials_errored, 0,
                  time.perf_counter() - start, stats.trials_run, final=True)
