"""`drake-walk robots tune FILE.yaml`: a small search for the gait that suits a robot.

Starting from the description's own gait and servos, a coordinate search over the
step period, the step length, the CoM height and the legs' servo gains (each tried a
little lower and higher, the best kept, for as many passes as the budget of short
walks allows; the walking speed kept at least MIN_SPEED_SHARE of the description's),
one walk at a time, each one as a `drake-walk sweep` trial walks it
(drake_walk.studies.sweep.trial). A walk is scored by its outcome first (every step
landed, no fall), then by its ZMP RMS error over the sole's size, with a penalty for a
servo peak torque past TORQUE_SHARE of its effort limit. The best gait is written
back into the description, each changed number with a comment giving the figures it
reached.
"""

import copy
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from drake_walk.common.errors import InputError

# The tried changes, in the search's order: (what, factors).
FACTORS = (("step_period", (1.15, 0.9)), ("half_step_length", (0.75, 1.25)),
           ("com_height", (1.02, 0.98)), ("leg_gains", (1.6, 0.6)))
TORQUE_SHARE = 0.9  # a servo peak beyond this share of its effort limit is penalised
# A slower gait always has the smaller ZMP error: the search keeps the walking speed
# (step length over period) at least this share of the description's own.
MIN_SPEED_SHARE = 0.8
FAILED = 1000.0  # a walk that fell or missed a step scores this less its steps landed
DEFAULT_BUDGET = 24
DEFAULT_STEPS = 4


@dataclass
class Candidate:
    step_period: float
    half_step_length: float
    com_height: float
    leg_kp: float
    leg_kd: float

    def speed(self) -> float:
        """The walking speed [m/s]: a step (twice the half step) per period."""
        return 2 * abs(self.half_step_length) / self.step_period

    def changed(self, what: str, factor: float) -> "Candidate":
        other = copy.copy(self)
        if what == "leg_gains":
            other.leg_kp = round(self.leg_kp * factor, -1)
            other.leg_kd = round(self.leg_kd * factor, 1)
        else:
            setattr(other, what, round(getattr(self, what) * factor, 3))
        return other


@dataclass
class Result:
    candidate: Candidate
    score: float
    summary: str
    row: dict = field(default_factory=dict)


def _scenario(robot_file: str, candidate: Candidate, steps: int):
    from drake_walk.config.scenario import default_scenario

    scenario = default_scenario(robot_file)
    gait = scenario.gait
    ratio = gait.double_support_change_time / gait.step_period
    gait.step_period = candidate.step_period
    gait.double_support_change_time = round(ratio * candidate.step_period, 4)
    gait.half_step_length = candidate.half_step_length
    gait.com_height = candidate.com_height
    servos = copy.copy(scenario.servo_gains())
    servos.leg_kp, servos.leg_kd = candidate.leg_kp, candidate.leg_kd
    scenario.robot.servos = servos
    scenario.walk.steps = steps
    return scenario


def _walk(scenario) -> dict:
    """One trial's figures: the sweep's walk metrics and the servo torques."""
    from drake_walk.analysis.report import servo_torque_metrics
    from drake_walk.analysis.walk_metrics import walk_metrics
    from drake_walk.builders.fall_monitor import fall_monitor
    from drake_walk.builders.simulation import simulate
    from drake_walk.builders.walk import build_walk_diagram
    from drake_walk.runs.walk import walk_log
    from drake_walk.studies.sweep.trial import outcome_of

    walk = build_walk_diagram(scenario, stepped=True)  # as a sweep's trial walks
    run = simulate(walk.diagram, walk.plant, walk.initial_q, walk.duration, scenario,
                   walk.loggers, monitor=fall_monitor(walk), setup=walk.setup)
    log = walk_log(walk, run, scenario, False)
    metrics = walk_metrics(log, walk.robot.description)
    metrics.update(servo_torque_metrics(log))
    metrics["outcome"] = outcome_of(metrics)
    return metrics


def score(row: dict, sole_length: float) -> float:
    """Lower is better: a failed walk scores FAILED less its steps; a completed one its
    ZMP RMS error (x and y together) over the sole's length, plus a penalty of 10 per
    unit of servo peak torque share past TORQUE_SHARE."""
    if row.get("outcome") != "completed":
        return FAILED - row.get("steps_completed", 0)
    zmp = math.hypot(*row["zmp_rms_error_m"])
    excess = max(0.0, row.get("servo_peak_torque_over_limit_max", 0.0) - TORQUE_SHARE)
    return zmp / sole_length + 10.0 * excess


def _summary(row: dict) -> str:
    if "error" in row:
        return row["error"]
    zmp = row.get("zmp_rms_error_m", [math.nan, math.nan])
    return (f"{row.get('steps_completed', 0)}/{row.get('steps_planned', 0)} steps, "
            f"{'fell' if row.get('fell') else 'no fall'}, ZMP RMS {100 * zmp[0]:.2f}, "
            f"{100 * zmp[1]:.2f} cm, peak torque "
            f"{row.get('servo_peak_torque_over_limit_max', math.nan):.2f} of its limit")


def evaluate(robot_file: str, candidate: Candidate, steps: int, sole_length: float,
             log=print) -> Result:
    from drake_walk.runs.preflight import check_runnable

    scenario = _scenario(robot_file, candidate, steps)
    try:
        check_runnable(scenario, "walk")
    except InputError as e:
        result = Result(candidate, math.inf, f"refused: {e}")
    else:
        row = _walk(scenario)
        result = Result(candidate, score(row, sole_length), _summary(row), row)
    log(f"  T {candidate.step_period:g} s, B {candidate.half_step_length:g} m, c_z "
        f"{candidate.com_height:g} m, leg_kp {candidate.leg_kp:g}: {result.summary}")
    return result


# Where each tuned number is in a drafted description: (block, key).
_FIELDS = {"step_period": ("gait", "step_period"),
           "double_support_change_time": ("gait", "double_support_change_time"),
           "half_step_length": ("gait", "half_step_length"),
           "com_height": ("gait", "com_height"),
           "nominal_com_height": ("", "nominal_com_height"),
           "leg_kp": ("servos", "leg_kp"), "leg_kd": ("servos", "leg_kd")}


def _line_index(lines: list[str], block: str, key: str) -> int | None:
    """The line of `key` (top level when block is '', else indented under `block:`)."""
    inside = block == ""
    for i, line in enumerate(lines):
        if block and re.match(rf"{block}:\s*(#.*)?$", line):
            inside = True
            continue
        if inside and block and line and not line.startswith(" "):
            inside = False
        pattern = rf"{key}:" if not block else rf"\s+{key}:"
        if inside and re.match(pattern, line):
            return i
    return None


def check_writable(text: str, path: str) -> None:
    """InputError unless every tuned number stands on a line of its own (the block
    style `robots new` drafts), so that it can be written back with its comment."""
    lines = text.splitlines()
    for name, (block, key) in _FIELDS.items():
        if _line_index(lines, block, key) is None:
            where = f"{block}.{key}" if block else key
            raise InputError(f"{path}: {where} is not on a line of its own: robots tune "
                             f"writes back descriptions in the block style robots new "
                             f"drafts (gait: and servos: with one field a line)")


def write_back(text: str, values: dict, note: str) -> str:
    lines = text.splitlines()
    for name, value in values.items():
        block, key = _FIELDS[name]
        i = _line_index(lines, block, key)
        indent = re.match(r"\s*", lines[i]).group(0)
        old = lines[i].split("#", 1)[0].split(":", 1)[1].strip()
        if float(old) == float(value):
            continue
        lines[i] = f"{indent}{key}: {value:g}  # tuned (was {old}): {note}"
    return "\n".join(lines) + "\n"


def tune(robot_file: str, steps: int = DEFAULT_STEPS, budget: int = DEFAULT_BUDGET,
         log=print) -> Result:
    """Searches (see the module docstring) and writes the best gait into robot_file;
    returns the best result. InputError (nothing run, nothing written) for a file it
    cannot load or write back."""
    from drake_walk.robots import load_robot_description

    if budget < 1:
        raise InputError(f"--budget {budget}: at least 1 walk")
    path = Path(robot_file)
    description = load_robot_description(robot_file)
    text = path.read_text()
    check_writable(text, robot_file)
    sole_length = min(leg.sole.length for leg in description.legs)
    start = Candidate(description.gait.step_period, description.gait.half_step_length,
                      description.gait.com_height, description.servos.leg_kp,
                      description.servos.leg_kd)
    log(f"robots tune: {description.name}, {steps}-step walks, at most {budget}")
    best = evaluate(robot_file, start, steps, sole_length, log)
    runs, improved = 1, True
    while improved and runs < budget:
        improved = False
        for what, factors in FACTORS:
            for factor in factors:
                if runs >= budget:
                    break
                candidate = best.candidate.changed(what, factor)
                if candidate.speed() < MIN_SPEED_SHARE * start.speed():
                    continue
                result = evaluate(robot_file, candidate, steps, sole_length, log)
                runs += 1
                if result.score < best.score - 1e-6:
                    best, improved = result, True
                    break  # this coordinate moved: on to the next
    if not math.isfinite(best.score) or best.score >= FAILED - steps:
        raise InputError(f"{robot_file}: no gait of the {runs} tried walked "
                         f"{steps} steps (best: {best.summary}); nothing written")
    c = best.candidate
    ratio = description.gait.double_support_change_time / description.gait.step_period
    values = {"step_period": c.step_period,
              "double_support_change_time": round(ratio * c.step_period, 4),
              "half_step_length": c.half_step_length, "com_height": c.com_height,
              "nominal_com_height": c.com_height, "leg_kp": c.leg_kp,
              "leg_kd": c.leg_kd}
    note = f"best of {runs} {steps}-step walks: {best.summary}"
    new_text = write_back(text, values, note)
    if new_text != text:
        import os
        import tempfile
        handle, temp = tempfile.mkstemp(dir=path.resolve().parent, prefix=".tune-",
                                        suffix=".yaml")
        with os.fdopen(handle, "w") as stream:
            stream.write(new_text)
        try:
            load_robot_description(temp)  # what is written still loads
            os.replace(temp, path)
        finally:
            if os.path.exists(temp):
                os.unlink(temp)
    log(f"robots tune: wrote {robot_file}: {note}")
    return best
