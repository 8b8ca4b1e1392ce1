"""`drake-walk bench`: our methods against what a Drake user would pick instead.

Three comparisons, each run in one process with the alternatives interleaved (A, B, C,
A, B, C, ...), so that a ratio compares like with like on a shared, possibly busy
machine:

1. planning (`bench_planning`): the closed-form CoM planner (`com_plan`) against
   `pydrake.planning.ZmpPlanner` (LQR) on the same footstep plans and desired ZMP;
2. resolution (`bench_resolution`): one control tick of the CoM Jacobian with embedded
   motion (`com_jacobian`) against a whole-body least-squares resolution and Drake's
   `DoDifferentialInverseKinematics`, from the same states and commands;
3. simulation (`bench_simulation`): the real-time factor of the walking diagram against
   the plant alone (same model, time step, contact model and servos), standing and
   replaying the walk (`plant_replay`: the plant's own cost of the walk's work).

Every timing is the median of repeated runs, with its spread (quartiles, min, max);
every ratio is the median of ratios of runs paired in time (with its quartiles). Where
a target is missed, the part's profile says where the time goes.

`run_bench(quick, out_dir)` writes `bench.json` (machine-readable; the headline keys are
HEADLINE_KEYS) and `bench.md` (the table a person reads) into `out_dir`, all at once.
"""

import json
import math
import os
import shlex
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from drake_walk.common.progress import progress_bar

from drake_walk.studies.bench.common import (
    fmt_list,
    fmt_number,
    git_revision,
    machine_info,
    met_text,
    package_versions,
)
from drake_walk.studies.bench.planning import run_planning
from drake_walk.studies.bench.resolution import run_resolution
from drake_walk.studies.bench.simulation import run_simulation
from drake_walk.common.errors import InputError
from drake_walk.robots import DEFAULT_ROBOT
from drake_walk.config.scenario import load_scenario
from drake_walk.runs.output_folder import atomic_output_dir

SCHEMA = "drake-walk-bench/1"

HEADLINE_KEYS = (
    "planner_speedup_vs_drake_zmp_planner",
    "planner_realisation_error_m",
    "drake_zmp_planner_realisation_error_m",
    "resolver_us_per_tick",
    "stacked_us_per_tick",
    "diffik_us_per_tick",
    "walking_real_time_factor",
    "plant_only_real_time_factor",
    "walking_to_plant_only_rtf_ratio",
    "reference_walking_to_plant_only_rtf_ratio",
    "default_walk_real_time_factor",
    "plant_replay_real_time_factor",
    "walking_to_plant_replay_rtf_ratio",
)
"""Keys of bench.json that the issue asks for (numbers; null only where not measured)."""


@dataclass(frozen=True)
class BenchSettings:
    """How much work each part does (repeats, ticks, simulated seconds)."""

    planning_repeats: int  # plans timed per footstep plan and planner
    planning_eval_samples: int  # single-sample evaluations timed per planner
    resolution_ticks: int  # control ticks timed per method
    resolution_profile_ticks: int  # ticks of the per-stage breakdown and profile
    sim_duration: float  # simulated seconds per timed run [s]
    sim_repeats: int  # timed runs per diagram (alternating)
    sim_profile_duration: float  # simulated seconds of the profiled run [s]
    sim_whole_walk: bool = False  # also time the whole default walk
    planning_compensation_repeats: int = 1  # compensated plans timed


QUICK = BenchSettings(planning_repeats=10, planning_eval_samples=300,
                      resolution_ticks=200, resolution_profile_ticks=100,
                      sim_duration=0.5, sim_repeats=2, sim_profile_duration=0.3)
FULL = BenchSettings(planning_repeats=200, planning_eval_samples=5000,
                     resolution_ticks=5000, resolution_profile_ticks=1000,
                     sim_duration=5.0, sim_repeats=3, sim_profile_duration=2.0,
                     sim_whole_walk=True, planning_compensation_repeats=3)


# ----- statistics --------------------------------------------------------------------


# ----- the machine ---------------------------------------------------------------------


def command_line(quick: bool, out_dir, robot: str = DEFAULT_ROBOT) -> str:
    """The `drake-walk bench` command that does this run."""
    return shlex.join(["drake-walk", "bench"] + (["--quick"] if quick else [])
                      + ([] if robot == DEFAULT_ROBOT else ["--robot", robot])
                      + ["--out", str(out_dir)])


# ----- targets -------------------------------------------------------------------------


# ----- the command ---------------------------------------------------------------------


def run_bench(quick: bool, out_dir, settings: BenchSettings | None = None,
              robot: str = DEFAULT_ROBOT) -> dict:
    """Runs the three comparisons and writes bench.json and bench.md into `out_dir`.

    `quick` selects the smoke-test sizes (QUICK, well under a minute) over FULL (the
    README figures, a few minutes); `settings` overrides both. The output folder is
    written all at once (drake_walk.runs.output_folder.atomic_output_dir). The resolution and the
    simulation run on `robot` (a bundled robot or a description file) with its default
    scenario. Returns the bench.json dictionary.
    """

    if not isinstance(quick, bool):
        raise InputError(f"quick = {quick!r}: must be True or False")
    if not isinstance(out_dir, (str, os.PathLike)) or not str(out_dir):
        raise InputError(f"out_dir = {out_dir!r}: must name a folder")
    scenario = load_scenario(None, robot)  # InputError for an unknown robot, before work
    if settings is None:
        settings = QUICK if quick else FULL
    elif not isinstance(settings, BenchSettings):
        raise InputError(f"settings = {settings!r}: must be a BenchSettings")

    with atomic_output_dir(out_dir) as staging:  # a bad out_dir fails before the work
        started = time.time()
        machine = machine_info()
        versions = package_versions()
        bar = progress_bar(3, "bench", unit="parts")
        parts = []
        for part in (run_planning, run_resolution, run_simulation):
            parts.append(part(settings, scenario))
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        planning, resolution, simulation = parts
        machine["load_average_at_end"] = machine_info()["load_average_1_5_15"]
        result = dict(
            schema=SCHEMA,
            command=command_line(quick, out_dir, robot),
            robot=scenario.robot_description().name,
            argv=list(sys.argv),
            quick=quick,
            settings=asdict(settings),
            started_utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
            wall_time_s=None,
            machine=machine,
            versions=versions,
            drake_version=versions["drake"],
            git_revision=git_revision(),
        )
        for part in (planning, resolution, simulation):
            result.update(part["headline"])
        result["targets"] = planning["targets"] + resolution["targets"] + \
            simulation["targets"]
        result["planning"] = planning["details"]
        result["resolution"] = resolution["details"]
        result["simulation"] = simulation["details"]
        result["wall_time_s"] = time.time() - started
        text = json.dumps(_json_ready(result), indent=2, allow_nan=False)
        (staging / "bench.json").write_text(text + "\n")
        (staging / "bench.md").write_text(
            markdown_report(result, (planning, resolution, simulation)))
    return json.loads(text)


def _json_ready(value):
    """Plain JSON types; non-finite floats become None (JSON has no NaN)."""
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        return _json_ready(value.tolist())
    return value


# ----- bench.md ------------------------------------------------------------------------


def markdown_report(result: dict, parts) -> str:
    """bench.md: the headline table, then each part's figures and profiles.

    `parts` are the run_planning, run_resolution and run_simulation results (each has
    `summary_rows` for the headline table and `markdown` for its own section).
    """
    machine = result["machine"]
    lines = [
        "# drake-walk bench",
        "",
        f"- command: `{result['command']}`",
        f"- machine: {machine['cpu_model']}, {machine['logical_cores']} logical cores "
        f"({machine['usable_cores']} usable), {machine['os']}",
        f"- load average (1, 5, 15 min) at start: "
        f"{fmt_list(machine['load_average_1_5_15'])}, at end: "
        f"{fmt_list(machine.get('load_average_at_end'))} (other work on the machine "
        "slows every method; the paired ratios are the robust figures)",
        f"- drake {result['versions']['drake']}, numpy {result['versions']['numpy']}, "
        f"Python {machine['python']}; revision {result['git_revision'] or 'unknown'}",
        f"- started {result['started_utc']}, took {result['wall_time_s']:.1f} s"
        + (" (--quick: smoke-test sizes, not figures to quote)" if result["quick"]
           else ""),
        "",
        "Timings are medians with their quartiles in brackets; a ratio is the median of "
        "ratios of runs paired in time (alternatives interleaved in one process).",
        "",
        "## Summary",
        "",
        "| figure | ours | alternative | ratio | target | met? |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for part in parts:
        lines += part["summary_rows"]
    lines += ["", "## Targets", "", "| target | value | bound | met? | note |",
              "| --- | --- | --- | --- | --- |"]
    for t in result["targets"]:
        lines.append(f"| {t['name']} | {fmt_number(t['value'])} | {t['text']} | "
                     f"{met_text(t['met'])} | {t['note']} |")
    for part in parts:
        lines += ["", *part["markdown"]]
    return "\n".join(lines) + "\n"


def bench_summary(out_dir) -> str:
    """What `drake-walk bench` prints: bench.md's summary section."""
    report = (Path(out_dir) / "bench.md").read_text()
    summary = report.split("## Summary", 1)[-1].split("\n## ", 1)[0].strip()
    return f"{summary}\n\nbench: wrote {out_dir}/bench.json and bench.md"
