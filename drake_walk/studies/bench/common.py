"""What the parts of `drake-walk bench` share: timing, statistics, machine facts,
targets and the Markdown helpers of bench.md."""

import cProfile
import gc
import math
import os
import platform
import pstats
import subprocess
import time
from importlib import metadata
from pathlib import Path

import numpy as np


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


def package_versions() -> dict:
    def version(name):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None
    return dict(drake=version("drake"), numpy=np.__version__,
                drake_walk=version("drake-walk") or version("drake_walk"))


def git_revision() -> str | None:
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
