"""`drake-walk sweep`: campaigns on Dask, rows kept per trial, resume after a kill.

The campaigns here are walks of one step with short stands (a few seconds each), on a
2-worker LocalCluster or on a scheduler and worker this test starts on localhost.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from sweep_trials import (
    FRAGILE_STEP_PERIOD,
    fake_push_trial,
    fragile_trial,
    push_threshold,
)

from drake_walk.cli import main
from drake_walk.studies.sweep import run_sweep
from drake_walk.studies.sweep.trial import run_trial

REPO = Path(__file__).resolve().parent.parent
SHORT_WALK = """
scenario:
  walk: {steps: 1, initial_standing_time: 0.2, final_standing_time: 0.2}
"""


def _campaign(tmp_path, grid: str, name="campaign.yaml") -> Path:
    path = tmp_path / name
    path.write_text(SHORT_WALK + grid)
    return path


FOUR = """
grid:
  - field: gait.step_period
    values: [0.8, 1.0]
  - field: controller.k_p[0]
    values: [3.0, 1.0]
"""


def _quiet(*args):
    pass


@pytest.fixture(scope="module")
def local_cluster():
    """One 2-worker LocalCluster (one thread per worker process) for the tests here
    that do not need a fresh one: starting one costs seconds. (`drake-walk sweep
    --workers 2` starting its own is the SIGKILL test's.)"""
    import logging

    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as cluster:
        yield cluster.scheduler_address


def test_four_trial_campaign_on_two_local_workers(tmp_path, local_cluster):
    campaign = _campaign(tmp_path, FOUR)
    out = tmp_path / "sweep"
    stats = run_sweep(campaign, out, scheduler=local_cluster, announce=_quiet)
    assert stats.workers == 2
    assert (stats.trials_total, stats.trials_run, stats.trials_reused) == (4, 4, 0)
    results = pd.read_parquet(out / "results.parquet")
    assert len(results) == 4 and results["trial_id"].is_unique
    assert sorted(zip(results["gait.step_period"], results["controller.k_p[0]"])) == [
        (0.8, 1.0), (0.8, 3.0), (1.0, 1.0), (1.0, 3.0)]
    # One-step walks on the paper's gains and gait: every one lands its step.
    assert list(results["outcome"]) == ["completed"] * 4
    assert (results["steps_completed"] == 1).all() and results["survived"].all()
    assert (results["zmp_rms_error_y_m"] > 0).all()
    # Different workers ran them (two processes, one thread each).
    assert results["worker"].nunique() == 2
    assert len(list((out / "trials").glob("*.parquet"))) == 4
    summary = (out / "summary.md").read_text()
    assert "4/4 (100.0 %)" in summary and "### By gait.step_period" in summary
    assert (out / "survival_map.png").read_bytes()[:4] == b"\x89PNG"
    # The same command again: nothing left to run.
    again = run_sweep(campaign, out, scheduler=local_cluster, announce=_quiet)
    assert (again.trials_total, again.trials_run, again.trials_reused) == (4, 0, 4)


def _trial_files(out: Path) -> dict:
    return {p.name: p.stat().st_mtime_ns for p in (out / "trials").glob("*.parquet")}


def test_a_sweep_killed_with_sigkill_resumes_with_only_the_missing_trials(tmp_path):
    # Standing walks (no step: the weight shifts and back, ~1 s simulated): the test
    # is about the store, so the trials are as short as a walk gets.
    campaign = tmp_path / "campaign.yaml"
    campaign.write_text("""
scenario:
  walk: {steps: 0, initial_standing_time: 0.1, final_standing_time: 0.1}
grid:
  - field: gait.step_period
    values: [0.6, 0.8]
  - field: controller.k_c[0]
    values: [6.6, 5.0]
""")
    out = tmp_path / "sweep"
    command = [sys.executable, "-m", "drake_walk.cli", "sweep", str(campaign), "--out",
               str(out), "--workers", "2"]
    process = subprocess.Popen(command, cwd=REPO, start_new_session=True,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and (
                not (out / "trials").is_dir() or len(_trial_files(out)) < 1):
            assert process.poll() is None, process.communicate()
            time.sleep(0.2)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the sweep and its worker processes
        process.wait()
    kept = _trial_files(out)
    assert 1 <= len(kept) < 4, "the kill came too late to leave trials missing"
    assert not (out / "results.parquet").exists()
    rerun = subprocess.run(command, cwd=REPO, capture_output=True, text=True,
                           timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"({4 - len(kept)} run, {len(kept)} reused)" in rerun.stdout
    after = _trial_files(out)
    assert len(after) == 4
    assert {name: after[name] for name in kept} == kept  # the finished ones untouched
    assert len(pd.read_parquet(out / "results.parquet")) == 4


def test_a_trial_that_raises_is_a_row_with_its_error(tmp_path, local_cluster):
    campaign = _campaign(tmp_path, f"""
grid:
  - field: gait.step_period
    values: [{FRAGILE_STEP_PERIOD}, 1.0]
""")
    out = tmp_path / "sweep"
    stats = run_sweep(campaign, out, scheduler=local_cluster,
                      trial_function=fragile_trial, announce=_quiet)
    assert stats.trials_errored == 1
    results = pd.read_parquet(out / "results.parquet").set_index("gait.step_period")
    broken = results.loc[FRAGILE_STEP_PERIOD]
    assert broken["outcome"] == "error" and not broken["survived"]
    assert "fragile trial" in broken["error"]
    assert results.loc[1.0, "outcome"] == "completed"
    assert "fragile trial" in (out / "summary.md").read_text()


def test_a_push_bisection_campaign_finds_each_cells_threshold(tmp_path, local_cluster):
    campaign = tmp_path / "push.yaml"
    campaign.write_text("""
scenario:
  walk: {steps: 6, push: {phase_step: 3, duration: 0.1}}
grid:
  - field: walk.push.direction_degrees
    linspace: [0.0, 270.0, 4]
  - field: walk.push.start_phase
    values: [0.0, 0.5]
feedforward_only: [false, true]
bisect: {field: walk.push.force, low: 0.0, high: 400.0, tolerance: 5.0}
plots:
  polar_angle: walk.push.direction_degrees
  polar_series: walk.push.start_phase
""")
    out = tmp_path / "sweep"
    stats = run_sweep(campaign, out, scheduler=local_cluster,
                      trial_function=fake_push_trial, announce=_quiet)
    cells = pd.read_parquet(out / "cells.parquet").to_dict("records")
    assert len(cells) == 4 * 2 * 2
    assert stats.trials_total == 16 * 8  # 400 N, then 7 midpoints to 5 N
    for cell in cells:
        largest = cell["largest_survived.walk.push.force"]
        threshold = push_threshold(cell["walk.push.direction_degrees"],
                                   cell["feedforward_only"])
        assert largest <= threshold < largest + 5.0
        assert cell["largest_survived_impulse_Ns"] == pytest.approx(0.1 * largest)
    summary = (out / "summary.md").read_text()
    assert "With feedback, 8 of 8 cells survive a push at least as large" in summary
    for plot in ("survival_map.png", "push_polar.png"):
        assert (out / plot).read_bytes()[:4] == b"\x89PNG"


def test_a_walk_that_raises_inside_the_trial_is_an_error_row():
    # Footsteps whose yaw jumps by 3 rad: the footstep plan refuses them at build time.
    from pydrake.common.yaml import yaml_dump_typed, yaml_load

    from drake_walk.config.scenario import Scenario
    scenario = yaml_load(data=yaml_dump_typed(Scenario()))
    scenario["walk"]["footsteps"] = [{"side": "left", "x": 0.1, "y": 0.09, "yaw": 3.0}]
    row = run_trial(scenario, False)
    assert row["outcome"] == "error" and row["survived"] is False
    assert row["error"].startswith("InputError") and "yaw" in row["error"]


def test_a_steered_trial_counts_the_landings_its_planner_decided():
    """A campaign of walk.commands: its rows count the online planner's landings and
    carry the command figures, as `drake-walk walk`'s metrics.json does."""
    from pydrake.common.yaml import yaml_dump_typed, yaml_load

    from drake_walk.config.scenario import Scenario, WalkCommand
    steered = Scenario()
    steered.walk.commands = [WalkCommand(0.5, 0.2), WalkCommand(2.5)]
    steered.walk.final_standing_time = 0.5
    row = run_trial(yaml_load(data=yaml_dump_typed(steered)), False)
    assert row["outcome"] == "completed", row["error"]
    assert row["steps_completed"] == row["steps_planned"] >= 3
    assert row["replans_refused"] == 0 and row["replan_max_com_jump"] <= 1e-9
    # At rest where its last two landings put it, not back at the start.
    assert row["final_position_error_m"] < 0.02
    assert row["distance_travelled_m"] > 0.3


def test_a_trial_the_walk_command_would_refuse_is_an_error_row_not_a_fall():
    # JVRC-1 at a 0.76 m CoM: its knees need more than the robot's checks allow, which
    # `drake-walk walk` refuses before simulating; a sweep's trial must not simulate it.
    from pydrake.common.yaml import yaml_dump_typed, yaml_load

    from drake_walk.config.scenario import default_scenario
    scenario = yaml_load(data=yaml_dump_typed(default_scenario("jvrc1")))
    scenario["gait"]["com_height"] = 0.76
    row = run_trial(scenario, False)
    assert row["outcome"] == "error" and row["survived"] is False
    assert "L_KNEE" in row["error"] and "effort limit" in row["error"]
    assert "steps_completed" not in row  # refused, not walked


def test_a_campaign_through_a_scheduler_and_worker_on_localhost(tmp_path):
    dask = Path(sys.executable).with_name("dask")
    scheduler_file = tmp_path / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    started = [subprocess.Popen(
        [str(dask), "scheduler", "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard", "--scheduler-file", str(scheduler_file)],
        cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        started.append(subprocess.Popen(
            [str(dask), "worker", "--scheduler-file", str(scheduler_file),
             "--nthreads", "1", "--nworkers", "1", "--no-dashboard"],
            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL))
        import json

        from distributed import Client
        address = json.loads(scheduler_file.read_text())["address"]
        with Client(address, timeout=30) as client:
            client.wait_for_workers(1, timeout=60)
        campaign = _campaign(tmp_path, """
grid:
  - field: walk.step_height
    values: [0.04]
""")
        out = tmp_path / "sweep"
        stats = run_sweep(campaign, out, scheduler=address, announce=_quiet)
        assert stats.workers == 1 and stats.trials_run == 1
        results = pd.read_parquet(out / "results.parquet")
        assert list(results["outcome"]) == ["completed"]
        assert "Dask scheduler tcp://127.0.0.1" in (out / "summary.md").read_text()

        # The scheduler going away mid-sweep stops the sweep (exit 1, one line); the
        # trials it did not finish are not rows, so a rerun runs them.
        standing = tmp_path / "standing.yaml"
        standing.write_text("""
scenario:
  walk: {steps: 0, initial_standing_time: 0.1, final_standing_time: 0.1}
grid:
  - field: gait.step_period
    values: [0.6, 0.7, 0.8, 0.9]
""")
        interrupted = tmp_path / "interrupted"
        sweep = subprocess.Popen(
            [sys.executable, "-m", "drake_walk.cli", "sweep", str(standing), "--out",
             str(interrupted), "--scheduler", address], cwd=REPO,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not list(
                (interrupted / "trials").glob("*.parquet")):
            time.sleep(0.1)
        started[0].kill()  # the scheduler
        _, err = sweep.communicate(timeout=120)
        rows = [pd.read_parquet(p) for p in (interrupted / "trials").glob("*.parquet")]
        assert sweep.returncode == 1, err
        last = err.strip().splitlines()[-1]  # after Dask's own "failed to reconnect"
        assert "scheduler went away" in last and "run the same command again" in last
        assert 1 <= len(rows) < 4
        assert all(row["outcome"][0] == "completed" for row in rows)
    finally:
        for process in reversed(started):
            process.terminate()
        for process in reversed(started):
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()


BAD_CAMPAIGNS = {
    "unknown campaign field": ("grids: []\n", "unknown campaign field 'grids'"),
    "unknown scenario path": ("grid:\n  - field: gait.step_perod\n    values: [1.0]\n",
                              "'step_perod'"),
    "bad value": ("grid:\n  - field: gait.step_period\n    values: [-1.0]\n",
                  "gait.step_period"),
    "text for a number": ("grid:\n  - field: gait.step_period\n    texts: [fast]\n",
                          "gait.step_period"),
    "unknown inline field": ("scenario:\n  gait: {speed: 1.0}\n", "scenario.gait.speed"),
    "bad base scenario": ("base_scenario: no_such_scenario.yaml\n",
                          "no_such_scenario.yaml"),
    "no values": ("grid:\n  - field: gait.step_period\n", "exactly one of"),
}


@pytest.mark.parametrize("case", sorted(BAD_CAMPAIGNS))
def test_a_bad_campaign_file_is_one_line_and_exit_2_and_writes_nothing(
        tmp_path, capfd, case):
    text, expected = BAD_CAMPAIGNS[case]
    campaign = tmp_path / "campaign.yaml"
    campaign.write_text(text)
    out = tmp_path / "out"
    start = time.monotonic()
    code = main(["sweep", str(campaign), "--out", str(out), "--workers", "2"])
    elapsed = time.monotonic() - start
    _, err = capfd.readouterr()
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and expected in err, err
    assert not out.exists()
    assert elapsed < 10


def test_workers_and_a_scheduler_together_are_refused(tmp_path, capfd):
    campaign = _campaign(tmp_path, FOUR)
    code = main(["sweep", str(campaign), "--out", str(tmp_path / "out"), "--workers",
                 "2", "--scheduler", "tcp://127.0.0.1:9"])
    _, err = capfd.readouterr()
    assert code == 2 and "give one or the other" in err
    assert not (tmp_path / "out").exists()


def test_an_unreachable_scheduler_is_one_line_and_exit_2_and_writes_nothing(
        tmp_path, capfd):
    campaign = _campaign(tmp_path, FOUR)
    out = tmp_path / "out"
    start = time.monotonic()
    code = main(["sweep", str(campaign), "--out", str(out), "--scheduler",
                 "tcp://127.0.0.1:9"])
    elapsed = time.monotonic() - start
    _, err = capfd.readouterr()
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and "tcp://127.0.0.1:9" in err, err
    assert not out.exists()
    assert elapsed < 10


@pytest.mark.slow
def test_the_shipped_friction_campaign_meets_its_target(tmp_path):
    # The target: friction 0.5 survives (0.3 did too when measured).
    campaign = REPO / "drake_walk" / "config" / "campaigns" / "friction.yaml"
    run_sweep(campaign, tmp_path / "friction", workers=2, announce=_quiet)
    results = pd.read_parquet(tmp_path / "friction" / "results.parquet")
    assert results.set_index("ground.friction").loc[0.5, "survived"]
