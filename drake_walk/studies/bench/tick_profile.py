"""Per-system, per-tick profile of a diagram's Python: which block costs what, and how
much of it is Drake calls, numpy calls and Python itself.

A `sys.setprofile` tracer over one simulation. Drake calls Python systems back from C++
(an output port's calc, a discrete update, a cache entry): every Python frame entered
while the innermost running function is a C function (AdvanceTo, an InputPort.Eval...)
opens a span of the system that owns it (the frame's `self`, or the `system` a helper
closed over; else its file). Time inside a span is split by what runs:

- Drake: C functions of pydrake (pybind11 methods: Eval, SetPositions, Jacobians...);
- numpy: C functions of numpy (np.array, concatenate, ndarray methods...). Array
  arithmetic through operators (a + b, a @ b) and ufuncs such as np.exp raise no
  profiler event and count as Python;
- Python: everything else (the interpreter running the system's code, math, builtins).

A span nested in another (a controller's Eval of an input that runs an estimator) is
the inner system's, and pauses the outer one. The tracer's own time is left out of
every figure (the clock is read at its entry and exit); the interpreter's cost of
calling it is calibrated (`event_bias`) and taken out per event, on average. A
system's cost per tick is the median of its spans times their number: a span during
which the process was descheduled (a loaded machine) is far longer than the others
and would dominate a sum. What the profile cannot see: Drake's own C++ between the
spans (the plant's step, the framework) and how the Python slows it (the plant's step
takes the same instructions in the walking diagram as alone, but more time).
"""

import sys
import time

import numpy as np

from pydrake.systems.framework import LeafSystem

from drake_walk.builders.stepping import make_loop_simulator

_CATEGORIES = ("drake", "numpy", "python")


def _c_category(function) -> str:
    module = getattr(function, "__module__", None)
    owner = getattr(function, "__self__", None)
    if owner is not None and not isinstance(owner, type(sys)):
        module = type(owner).__module__ if module is None or module == "builtins" \
            else module
        owner_module = type(owner).__module__ or ""
        if owner_module.startswith("pydrake"):
            return "drake"
        if owner_module.startswith("numpy"):
            return "numpy"
    module = module or ""
    if module.startswith("pydrake"):
        return "drake"
    if module.startswith("numpy"):
        return "numpy"
    return "python"


def _system_label(frame) -> str:
    """The name of the system whose callback `frame` runs."""
    local = frame.f_locals
    for key in ("self", "system"):
        candidate = local.get(key)
        if isinstance(candidate, LeafSystem):
            name = candidate.get_name()
            return f"{name} ({type(candidate).__name__})"
    code = frame.f_code
    return f"{code.co_filename.rsplit('/', 1)[-1]}:{code.co_name}"


class _Tracer:
    """The profile hook: a stack of frames, each (is_c_call, category, span); a span
    is [drake, numpy, python seconds, drake, numpy, python events]."""

    def __init__(self):
        # (system label, callback name) -> list of finished spans
        self.spans = {}
        # The bottom entry is the simulator's C++ outside any span.
        self.stack = [(True, "outside", None, None)]
        self.last = time.perf_counter()
        self.inside = 0.0  # the tracer's own time, as its clock sees it

    def __call__(self, frame, event, arg):
        now = time.perf_counter()
        stack = self.stack
        is_c, category, span, key = stack[-1]
        if span is not None:
            slot = _SLOT[category]
            span[slot] += now - self.last
            span[slot + 3] += 1
        if event == "call":
            if is_c and category in ("drake", "outside"):
                # Called back from Drake's C++: a system's span starts.
                stack.append((False, "python", [0.0, 0.0, 0.0, 0, 0, 0],
                              (_system_label(frame), frame.f_code.co_name)))
            else:
                stack.append((False, "python", span, None))
        elif event == "c_call":
            stack.append((True, _c_category(arg), span, None))
        elif event in ("return", "c_return", "c_exception"):
            if len(stack) > 1:
                stack.pop()
                if key is not None:  # a span's root returns: the span is done
                    self.spans.setdefault(key, []).append(span)
        self.last = time.perf_counter()
        self.inside += self.last - now


_SLOT = {"drake": 0, "numpy": 1, "python": 2}


def _noop():
    return None


def event_bias(repeats: int = 20000) -> float:
    """The time [s] the tracer adds per event that its own clock does not see (the
    interpreter's call into it): a loop of calls to a Python and a C function timed
    without and with the tracer, less the tracer's own measured time, per event."""
    values = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(repeats):
            _noop()
            abs(1)
        plain = time.perf_counter() - start
        tracer = _Tracer()
        sys.setprofile(tracer)
        start = time.perf_counter()
        for _ in range(repeats):
            _noop()
            abs(1)
        traced = time.perf_counter() - start
        sys.setprofile(None)
        values.append((traced - tracer.inside - plain) / (4 * repeats))
    return max(0.0, float(min(values)))  # the least disturbed trial


def run_tick_profile(diagram, plant, initial_q, duration: float, scenario) -> dict:
    """Simulates `duration` s of `diagram` under the tracer; per-system costs per
    control tick [us], split into Drake, numpy and Python, and the run's wall time."""
    simulator = make_loop_simulator(diagram, plant, initial_q, scenario.simulator,
                                    scenario.ground)
    simulator.Initialize()
    bias = event_bias()
    tracer = _Tracer()
    start_process = time.process_time()
    start = time.perf_counter()
    sys.setprofile(tracer)
    try:
        simulator.AdvanceTo(duration)
    finally:
        sys.setprofile(None)
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_process
    ticks = duration / scenario.control_period
    by_system = {}
    for (label, callback), spans in tracer.spans.items():
        records = np.array(spans, dtype=float)
        # Less what the tracer itself added, per event.
        seconds = np.maximum(records[:, :3] - bias * records[:, 3:], 0.0)
        total = seconds.sum(axis=1)
        entry = by_system.setdefault(label, dict(
            spans=0, total=0.0, robust=0.0, split=np.zeros(3), callbacks={}))
        # The median span times the count is robust to the run being descheduled
        # (a span that was is far longer than the others); the sum is not.
        robust = float(np.median(total)) * len(total)
        entry["spans"] += len(total)
        entry["total"] += float(total.sum())
        entry["robust"] += robust
        entry["split"] += seconds.sum(axis=0)
        entry["callbacks"][callback] = dict(
            calls_per_tick=len(total) / ticks,
            median_us_per_call=1e6 * float(np.median(total)),
            us_per_tick=1e6 * robust / ticks)
    rows = []
    for label, entry in by_system.items():
        shares = entry["split"] / max(float(entry["split"].sum()), 1e-15)
        us = 1e6 * entry["robust"] / ticks
        rows.append(dict(
            system=label, us_per_tick=us, sum_us_per_tick=1e6 * entry["total"] / ticks,
            calls_per_tick=entry["spans"] / ticks,
            **{f"{c}_us_per_tick": us * shares[i] for i, c in enumerate(_CATEGORIES)},
            callbacks=dict(sorted(entry["callbacks"].items(),
                                  key=lambda item: -item[1]["us_per_tick"]))))
    rows.sort(key=lambda row: -row["us_per_tick"])
    python_total = sum(row["us_per_tick"] for row in rows)
    return dict(simulated_s=duration, control_ticks=ticks,
                profiled_wall_us_per_tick=1e6 * wall / ticks,
                profiled_cpu_us_per_tick=1e6 * cpu / ticks,
                event_bias_us=1e6 * bias, systems_us_per_tick=python_total, systems=rows)
