"""`drake-walk bench`: our methods against what a Drake user would pick instead (issue #5).

Three comparisons, each run in one process with the alternatives interleaved (A, B, C,
A, B, C, ...), so that a ratio compares like with like on a shared, possibly busy
machine:

1. planning (`bench_planning`): the closed-form CoM planner (`com_plan`) against
   `pydrake.planning.ZmpPlanner` (LQR) on the same footstep plans and desired ZMP;
2. resolution (`bench_resolution`): one control tick of the CoM Jacobian with embedded
   motion (`com_jacobian`) against a whole-body least-squares resolution and Drake's
   `DoDifferentialInverseKinematics`, from the same states and commands;
3. simulation (`bench_simulation`): the real-time factor of the walking diagram against
   the plant alone (same model, time step, contact model and servos).

Every timing is the median of repeated runs, with its spread (quartiles, min, max);
every ratio is the median of ratios of runs paired in time (with its quartiles). Where
a target is missed, the part's profile says where the time goes.

`run_bench(quick, out_dir)` writes `bench.json` (machine-readable; the headline keys are
HEADLINE_KEYS) and `bench.md` (the table a person reads) into `out_dir`, all at once.
"""

import cProfile
import gc
import json
import math
import os
import platform
import pstats
import shlex
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from drake_walk.errors import InputError
from drake_walk.output import atomic_output_dir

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


QUICK = BenchSettings(planning_repeats=10, planning_eval_samples=300,
                      resolution_ticks=200, resolution_profile_ticks=100,
                      sim_duration=0.5, sim_repeats=2, sim_profile_duration=0.3)
FULL = BenchSettings(planning_repeats=200, planning_eval_samples=5000,
                     resolution_ticks=5000, resolution_profile_ticks=1000,
                     sim_duration=5.0, sim_repeats=3, sim_profile_duration=2.0)


# ----- statistics --------------------------------------------------------------------


def summary(samples, scale: float = 1.0) -> dict:
    """Median and spread of repeated measurements, each multiplied by `scale`.

    Returns median, p25, p75 (quartiles), min, max and n.
    """
    x = np.asarray(samples, dtype=float).ravel() * scale
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ValueError("summary: needs at least one finite sample")
    p25, median, p75 = np.percentile(x, [25, 50, 75])
    return dict(median=float(median), p25=float(p25), p75=float(p75),
                min=float(x.min()), max=float(x.max()), n=int(x.size))


def paired_ratio(numerator, denominator) -> dict:
    """summary() of the ratios of runs paired in time (same round, same state)."""
    num = np.asarray(numerator, dtype=float)
    den = np.asarray(denominator, dtype=float)
    return summary(num / den)


class Stopwatch:
    """Times calls with perf_counter, with the garbage collector held off meanwhile.

    `with Stopwatch() as sw: ...; sw.time(f, *args)` returns (f's result, seconds).
    """

    def __enter__(self):
        self._gc_was_enabled = gc.isenabled()
        gc.collect()
        gc.disable()
        return self

    def __exit__(self, *exc):
        if self._gc_was_enabled:
            gc.enable()
        return False

    @staticmethod
    def time(function, *args):
        start = time.perf_counter()
        result = function(*args)
        return result, time.perf_counter() - start


def profile_top(function, count: int = 10, per: float = 1.0,
                per_label: str = "call") -> dict:
    """Runs `function()` under cProfile; the `count` entries with the most own time.

    Each entry: function (file:line name), calls and own/cumulative time [ms], divided
    by `per` (e.g. the number of plans or ticks run) and labelled `per_label`; plus the
    share of the total. Built-in (C++ or C) functions show as `{built-in ...}`.
    """
    profiler = cProfile.Profile()
    profiler.enable()
    function()
    profiler.disable()
    stats = pstats.Stats(profiler)
    total = max(stats.total_tt, 1e-12)
    rows = []
    for (file, line, name), (_, calls, own, cumulative, _) in stats.stats.items():
        rows.append((own, calls, cumulative, _function_label(file, line, name)))
    rows.sort(reverse=True)
    return dict(
        per=per_label, total_ms=1e3 * total / per,
        top=[dict(function=label, calls=calls / per, own_ms=1e3 * own / per,
                  cumulative_ms=1e3 * cumulative / per, share=own / total)
             for own, calls, cumulative, label in rows[:count]])


def _function_label(file: str, line: int, name: str) -> str:
    if file == "~":
        return name  # e.g. "<built-in method numpy...>"
    path = Path(file)
    parts = path.parts
    if "site-packages" in parts:
        short = "/".join(parts[parts.index("site-packages") + 1:])
    elif "drake_walk" in parts:
        short = "/".join(parts[parts.index("drake_walk"):])
    else:
        short = path.name
    return f"{short}:{line} {name}"


# ----- the machine ---------------------------------------------------------------------


def machine_info() -> dict:
    """CPU model and cores, OS, Python, and the load average (1, 5, 15 min) now."""
    cpu_model, physical_cores = None, None
    try:
        text = Path("/proc/cpuinfo").read_text()
        for line in text.splitlines():
            key, _, value = line.partition(":")
            key = key.strip()
            if key == "model name" and cpu_model is None:
                cpu_model = value.strip()
            elif key == "cpu cores" and physical_cores is None:
                physical_cores = int(value.strip())
    except (OSError, ValueError):
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = os.cpu_count()
    return dict(
        cpu_model=cpu_model or platform.processor() or platform.machine(),
        logical_cores=os.cpu_count(), usable_cores=usable,
        physical_cores_per_socket=physical_cores,
        os=platform.platform(), python=platform.python_version(),
        load_average_1_5_15=list(os.getloadavg()) if hasattr(os, "getloadavg") else None)


def _versions() -> dict:
    def version(name):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None
    return dict(drake=version("drake"), numpy=np.__version__,
                drake_walk=version("drake-walk") or version("drake_walk"))


def _git_revision() -> str | None:
    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    if head.returncode != 0:
        return None
    return head.stdout.strip() + ("+local-changes" if dirty.stdout.strip() else "")


def command_line(quick: bool, out_dir) -> str:
    """The `drake-walk bench` command that does this run."""
    return shlex.join(["drake-walk", "bench"] + (["--quick"] if quick else [])
                      + ["--out", str(out_dir)])


# ----- targets -------------------------------------------------------------------------


def target(name: str, value, bound: float, kind: str, unit: str = "",
           note: str = "") -> dict:
    """One target of the issue: `value` must be >= bound (kind "min") or <= / < bound
    ("max", "below"). met is None when the value was not measured."""
    if value is None or not math.isfinite(value):
        met = None
    elif kind == "min":
        met = value >= bound
    elif kind == "max":
        met = value <= bound
    elif kind == "below":
        met = value < bound
    else:
        raise ValueError(f"target kind {kind!r}")
    symbol = {"min": ">=", "max": "<=", "below": "<"}[kind]
    return dict(name=name, value=value, bound=bound, kind=kind,
                text=f"{symbol} {bound:g}{unit}", met=met, note=note)


# ----- the command ---------------------------------------------------------------------


def run_bench(quick: bool, out_dir, settings: BenchSettings | None = None) -> dict:
    """Runs the three comparisons and writes bench.json and bench.md into `out_dir`.

    `quick` selects the smoke-test sizes (QUICK, well under a minute) over FULL (the
    README figures, a few minutes); `settings` overrides both. The output folder is
    written all at once (drake_walk.output.atomic_output_dir). Returns the bench.json
    dictionary.
    """
    from drake_walk.bench_planning import run_planning
    from drake_walk.bench_resolution import run_resolution
    from drake_walk.bench_simulation import run_simulation

    if not isinstance(quick, bool):
        raise InputError(f"quick = {quick!r}: must be True or False")
    if not isinstance(out_dir, (str, os.PathLike)) or not str(out_dir):
        raise InputError(f"out_dir = {out_dir!r}: must name a folder")
    if settings is None:
        settings = QUICK if quick else FULL
    elif not isinstance(settings, BenchSettings):
        raise InputError(f"settings = {settings!r}: must be a BenchSettings")

    with atomic_output_dir(out_dir) as staging:  # a bad out_dir fails before the work
        started = time.time()
        machine = machine_info()
        versions = _versions()
        planning = run_planning(settings)
        resolution = run_resolution(settings)
        simulation = run_simulation(settings)
        machine["load_average_at_end"] = machine_info()["load_average_1_5_15"]
        result = dict(
            schema=SCHEMA,
            command=command_line(quick, out_dir),
            argv=list(sys.argv),
            quick=quick,
            settings=asdict(settings),
            started_utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(started)),
            wall_time_s=None,
            machine=machine,
            versions=versions,
            drake_version=versions["drake"],
            git_revision=_git_revision(),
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


def fmt_number(value, digits: int = 3) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(value)
    value = float(value)
    if not math.isfinite(value):
        return "n/a"
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


def fmt_spread(s: dict | None, digits: int = 3) -> str:
    if s is None:
        return "n/a"
    return (f"{fmt_number(s['median'], digits)} [{fmt_number(s['p25'], digits)}, "
            f"{fmt_number(s['p75'], digits)}]")


def met_text(met) -> str:
    return {True: "yes", False: "**no**", None: "not measured"}[met]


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


def speedup_text(speedup) -> str:
    """A time ratio alternative / ours as words: "12.3x faster" or "2.5x slower"."""
    if speedup is None or not math.isfinite(speedup) or speedup <= 0:
        return "n/a"
    if speedup >= 1:
        return f"{fmt_number(speedup)}x faster"
    return f"{fmt_number(1 / speedup)}x slower"


def fmt_list(values) -> str:
    return "n/a" if values is None else ", ".join(f"{v:.2f}" for v in values)


def profile_markdown(profile: dict, title: str) -> list[str]:
    """A profile_top() result as a Markdown table."""
    lines = [f"{title} (total {profile['total_ms']:.3g} ms per {profile['per']}):", "",
             f"| function | calls per {profile['per']} | own ms | cumulative ms | share |",
             "| --- | --- | --- | --- | --- |"]
    for row in profile["top"]:
        lines.append(f"| `{row['function']}` | {row['calls']:.3g} | {row['own_ms']:.3g} | "
                     f"{row['cumulative_ms']:.3g} | {100 * row['share']:.0f}% |")
    return lines
