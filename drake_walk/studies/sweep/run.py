"""`drake-walk sweep`: load and check a campaign, run it on Dask, consolidate."""

import shutil
import time

from drake_walk.common.errors import InputError
from drake_walk.studies.sweep.campaign import load_campaign
from drake_walk.studies.sweep.engine import Progress, SweepStats, connect, make_cells, run_cells
from drake_walk.studies.sweep.report import write_consolidation
from drake_walk.studies.sweep.store import TrialStore
from drake_walk.studies.sweep.trial import run_trial


def run_sweep(campaign_file, out_dir, workers: int | None = None,
              scheduler: str | None = None, trial_function=run_trial,
              announce=print, progress: Progress | None = None) -> SweepStats:
    """Runs the campaign into `out_dir` (an incremental store, see sweep.store).

    Everything that can be refused is refused before anything is written: the
    campaign file and every trial's scenario, the output folder, the scheduler."""
    if workers is not None and scheduler:
        raise InputError(f"--workers {workers} with --scheduler {scheduler}: the "
                         f"scheduler's workers run the trials; give one or the other")
    loaded = load_campaign(campaign_file)
    cells = make_cells(loaded)
    store = TrialStore(out_dir)
    client, cluster = connect(workers, scheduler)
    stats = SweepStats()
    try:
        stats.workers = len(client.scheduler_info()["workers"])
        stats.dashboard = client.dashboard_link or "(none)"
        engine = f"Dask scheduler {scheduler}" if scheduler else "Dask LocalCluster"
        announce(f"sweep: {loaded.path.name}: {len(cells)} "
                 f"{'bisection cells' if loaded.campaign.bisect else 'trials'} on "
                 f"{engine} ({stats.workers} workers); dashboard {stats.dashboard}")
        store.open()
        shutil.copyfile(loaded.path, store.folder / "campaign.yaml")
        store.write_manifest({"campaign": str(loaded.path), "engine": engine,
                              "workers": stats.workers, "status": "running"})
        start = time.perf_counter()
        run_cells(cells, store, client, stats, trial_function=trial_function,
                  progress=progress)
        stats.wall_time_s = time.perf_counter() - start
        store.write_manifest({
            "campaign": str(loaded.path), "engine": engine, "workers": stats.workers,
            "status": "complete",
            "trials": stats.trials_total, "trials_run": stats.trials_run,
            "trials_reused": stats.trials_reused, "wall_time_s": stats.wall_time_s,
            "trials_per_hour": (stats.trials_run / stats.wall_time_s * 3600
                                if stats.wall_time_s > 0 else None)})
        write_consolidation(store, loaded, cells, stats, engine)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return stats


def sweep_summary(stats, out_dir) -> str:
    """The one line `drake-walk sweep` prints of a finished campaign."""
    return (f"sweep: {stats.trials_total} trials ({stats.trials_run} run, "
            f"{stats.trials_reused} reused), {stats.trials_failed} failed, "
            f"{stats.trials_errored} errors, {stats.wall_time_s:.0f} s; wrote {out_dir}")
