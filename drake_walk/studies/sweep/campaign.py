"""Campaign files: a base scenario and axes over its fields, expanded into trials.

A campaign is a dataclass loaded like a scenario (every key checked by
`drake_walk.common.yaml_files`, then `yaml_load_typed`). Its trials are plain mappings of the
whole scenario (the defaults, the base scenario file, the inline `scenario` overrides,
then each axis's value at its dotted path), each checked and validated as a scenario
before any trial runs. A trial's identity is the hash of that mapping and its run mode,
so the same trial in a rerun (or in another campaign) is recognised and not run twice.
"""

import contextlib
import copy
import dataclasses
import hashlib
import itertools
import json
import math
import re
import typing
from dataclasses import dataclass, field

from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed

from drake_walk.common.errors import InputError
from drake_walk.config.scenario import Scenario
from drake_walk.robots.catalog import DEFAULT_ROBOT, load_robot_description
from drake_walk.common.yaml_files import check_keys, check_value, load_yaml_file
from drake_walk.common.paths import scenarios_dir

# The pseudo-field of the run mode: the controller's feedback on, or feed-forward only.
FEEDFORWARD_ONLY = "feedforward_only"


@dataclass
class Axis:
    """One axis: a scenario field by dotted path (`gait.step_period`,
    `controller.k_p[0]`, `walk.push.direction`) and the values it takes.

    Exactly one of: `values` (numbers) or `texts` (strings) or `linspace`
    ([first, last, count]) for a grid axis; `uniform` ([low, high]) or `normal`
    ([mean, standard deviation]) for a random axis (drawn `samples.count` times)."""

    field: str = ""
    values: list[float] = dataclasses.field(default_factory=list)
    texts: list[str] = dataclasses.field(default_factory=list)
    linspace: list[float] = dataclasses.field(default_factory=list)
    uniform: list[float] = dataclasses.field(default_factory=list)
    normal: list[float] = dataclasses.field(default_factory=list)


@dataclass
class Samples:
    """Random axes: `count` draws of every axis together, from `seed`."""

    count: int = 0
    seed: int = 0
    axes: list[Axis] = field(default_factory=list)


@dataclass
class Bisection:
    """Per grid cell, the largest value of `field` that the robot survives, found by
    bisection on [low, high] to `tolerance`: `high` is tried first (a cell that
    survives it is reported as surviving >= high), then the midpoints; `low` is taken
    as survived without a trial."""

    field: str = ""
    low: float = 0.0
    high: float = 0.0
    tolerance: float = 5.0


@dataclass
class Plots:
    """Which axes the plots show (default: the first two grid axes)."""

    survival_map: list[str] = field(default_factory=list)  # two axis fields
    # Push-recovery polar plot: the angle axis (degrees) and the series axis.
    polar_angle: str = ""
    polar_series: str = ""


@dataclass
class Campaign:
    """A sweep: the base scenario, grid axes (every combination), random samples,
    the run modes, and optionally a bisection per cell."""

    description: str = ""
    # A scenario file (relative to the campaign file, or a bundled scenario's name,
    # e.g. 'lateral_push'); empty: the defaults.
    base_scenario: str = ""
    # Inline overrides of the base scenario (any scenario field).
    scenario: Scenario = field(default_factory=Scenario)
    grid: list[Axis] = field(default_factory=list)
    samples: Samples = field(default_factory=Samples)
    # Each trial runs once per mode listed: false = with feedback, true = feed-forward.
    feedforward_only: list[bool] = field(default_factory=lambda: [False])
    bisect: typing.Optional[Bisection] = None
    plots: Plots = field(default_factory=Plots)
    # Scenario overrides for the trials of one robot (keyed by robot.description: a
    # robot's own CoM height on stairs, say), over the base scenario and under the
    # axes.
    per_robot: dict[str, Scenario] = field(default_factory=dict)


@dataclass
class Trial:
    """One walk to run: the whole scenario as a mapping, the mode, and the values of
    the campaign's axes (the row's parameter columns)."""

    scenario: dict
    feedforward_only: bool
    parameters: dict

    @property
    def trial_id(self) -> str:
        return trial_id(self.scenario, self.feedforward_only)


def trial_id(scenario: dict, feedforward_only: bool) -> str:
    """The hash of a trial's parameters: equal for equal trials, whatever campaign."""
    text = json.dumps({"scenario": scenario, FEEDFORWARD_ONLY: feedforward_only},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


_PATH_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


def _fields_of(schema) -> dict:
    if dataclasses.is_dataclass(schema):
        return {f.name: f.type for f in dataclasses.fields(schema)}
    if hasattr(schema, "__fields__"):
        return {f.name: f.type for f in schema.__fields__}
    return {}


def _strip_optional(kind):
    if getattr(kind, "__origin__", None) is typing.Union:
        (kind,) = [t for t in kind.__args__ if t is not type(None)]
    return kind


def parse_path(path: str, where: str) -> tuple[list, type]:
    """The keys (names and list indices) of a dotted scenario path, and the type of
    the field it names; InputError naming it if no such scenario field exists."""
    if not path:
        raise InputError(f"{where}.field is empty: name a scenario field by its dotted "
                         f"path, e.g. gait.step_period")
    keys = []
    kind = Scenario
    for part in path.split("."):
        match = _PATH_PART.match(part)
        fields = _fields_of(kind)
        if not match or match.group(1) not in fields:
            valid = ", ".join(sorted(fields)) or "(none: not a mapping)"
            raise InputError(f"{where}.field = {path!r}: no scenario field "
                             f"'{part}' here; valid fields are {valid}")
        keys.append(match.group(1))
        kind = _strip_optional(fields[match.group(1)])
        for index in re.findall(r"\[(\d+)\]", match.group(2)):
            if getattr(kind, "__origin__", None) is not list:
                raise InputError(f"{where}.field = {path!r}: '{match.group(1)}' is not "
                                 f"a list, it takes no index")
            keys.append(int(index))
            (kind,) = kind.__args__
    if _fields_of(kind):
        raise InputError(f"{where}.field = {path!r}: names a group of fields; name one "
                         f"of {', '.join(sorted(_fields_of(kind)))}")
    return keys, kind


def set_path(data: dict, keys: list, value, path: str) -> None:
    node = data
    for key in keys[:-1]:
        if isinstance(key, int):
            if not isinstance(node, list) or key >= len(node):
                raise InputError(f"field {path!r}: index {key} is out of the list "
                                 f"{node!r}")
            node = node[key]
        else:
            node = node.setdefault(key, {})
    last = keys[-1]
    if isinstance(last, int) and (not isinstance(node, list) or last >= len(node)):
        raise InputError(f"field {path!r}: index {last} is out of the list {node!r}")
    node[last] = value


def get_path(data: dict, keys: list):
    for key in keys:
        data = data[key]
    return data


def _coerce(value, kind, path: str):
    """An axis value in the kind of its field (a whole float for an int field)."""
    if kind is int:
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if not isinstance(value, int):
            raise InputError(f"axis {path!r}: value {value!r} must be a whole number")
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    return value


def _merge(base: dict, overrides: dict) -> dict:
    """`overrides` deep-merged over `base` (mappings merge, anything else replaces)."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def scenario_from_mapping(data: dict, where: str = "trial") -> Scenario:
    """The validated Scenario of a whole-scenario mapping (what a trial carries)."""
    try:
        check_keys(data, Scenario, "", "scenario")
        scenario = yaml_load_typed(schema=Scenario, data=json.dumps(data))
        scenario.validate()
    except InputError as e:
        raise InputError(f"{where}: {e}") from None
    except Exception as e:  # yaml_load_typed's own complaint
        raise InputError(f"{where}: {type(e).__name__}: {str(e).splitlines()[0]}"
                         ) from None
    return scenario


def _grid_values(axis: Axis, where: str) -> list:
    given = [name for name in ("values", "texts", "linspace", "uniform", "normal")
             if getattr(axis, name)]
    if len(given) != 1:
        raise InputError(
            f"{where} ({axis.field or 'no field'}): give exactly one of values, texts, "
            f"linspace, uniform, normal (got {', '.join(given) or 'none'})")
    kind = given[0]
    if kind in ("uniform", "normal"):
        return kind
    if kind == "linspace":
        if len(axis.linspace) != 3 or not float(axis.linspace[2]).is_integer() or (
                axis.linspace[2] < 1):
            raise InputError(f"{where}.linspace = {axis.linspace!r}: must be [first, "
                             f"last, count] with a whole count >= 1")
        return np.linspace(axis.linspace[0], axis.linspace[1],
                           int(axis.linspace[2])).round(12).tolist()
    values = list(getattr(axis, kind))
    if kind == "values" and not all(math.isfinite(v) for v in values):
        raise InputError(f"{where}.values = {values!r}: must be finite numbers")
    return values


@dataclass
class LoadedCampaign:
    """A campaign file, checked, with its base scenario mapping."""

    campaign: Campaign
    path: Path
    base: dict  # the whole base scenario as a mapping
    text: str  # the campaign file as written
    # The gait fields the campaign's scenarios set (base_scenario, inline): each
    # trial's other gait fields are its robot's own.
    gait_fields_set: frozenset = frozenset()
    # per_robot as written: robot name -> the scenario fields it overrides.
    per_robot: dict = field(default_factory=dict)

    def axis_fields(self) -> list[str]:
        fields = [a.field for a in self.campaign.grid]
        fields += [a.field for a in self.campaign.samples.axes]
        if len(self.campaign.feedforward_only) > 1:
            fields.append(FEEDFORWARD_ONLY)
        return fields


def _bundled_scenario(name: str) -> Path | None:
    path = scenarios_dir() / f"{name}.yaml"
    return path if path.is_file() else None


def load_campaign(path: str | Path) -> LoadedCampaign:
    """The campaign file at `path`, every key and its base scenario checked;
    InputError (one line naming the field) otherwise."""
    path = Path(path)
    campaign = load_yaml_file(path, Campaign, "campaign")
    raw = yaml_load(filename=str(path)) or {}
    base = yaml_load(data=yaml_dump_typed(Scenario()))
    gait_fields_set = set()
    if campaign.base_scenario:
        scenario_path = path.parent / campaign.base_scenario
        if not scenario_path.is_file():
            scenario_path = _bundled_scenario(campaign.base_scenario) or scenario_path
        load_yaml_file(scenario_path, Scenario, "scenario")  # checks its keys
        base_file = yaml_load(filename=str(scenario_path)) or {}
        gait_fields_set |= set(base_file.get("gait") or {})
        base = _merge(base, base_file)
    inline = raw.get("scenario") or {}
    gait_fields_set |= set(inline.get("gait") or {})
    per_robot = raw.get("per_robot") or {}
    for robot, overrides in per_robot.items():
        check_keys(overrides or {}, Scenario, f"per_robot.{robot}", "campaign")
    check_keys(inline, Scenario, "scenario", "campaign")
    base = _merge(base, inline)
    scenario_from_mapping(base, "campaign base scenario")
    if not campaign.feedforward_only:
        raise InputError("campaign feedforward_only = []: list at least one mode "
                         "(false: feedback, true: feed-forward only)")
    return LoadedCampaign(campaign=campaign, path=path, base=base,
                          text=path.read_text(),
                          gait_fields_set=frozenset(gait_fields_set),
                          per_robot={str(k): v or {} for k, v in per_robot.items()})


def _with_settings(data: dict, settings) -> dict:
    """`data` with each (field name, keys, value) of `settings` set in it."""
    for name, keys, value in settings:
        set_path(data, keys, value, name)
    return data


def _robot_of(data: dict) -> str:
    return (data.get("robot") or {}).get("description", DEFAULT_ROBOT)


def _with_the_robots_own_gait(data: dict, fields_set: set, own_gaits: dict) -> None:
    """Gives the trial's scenario mapping its robot's own gait (as `walk --robot`
    does), but for the gait fields in `fields_set`, which the campaign chose."""
    robot = _robot_of(data)
    if robot not in own_gaits:
        try:
            gait = load_robot_description(robot).gait
        except InputError:
            return  # the trial's validation names the bad robot
        own_gaits[robot] = yaml_load(data=yaml_dump_typed(gait))
    gait = data.setdefault("gait", {})
    for key, value in own_gaits[robot].items():
        if key not in fields_set:
            gait[key] = value


def expand_trials(loaded: LoadedCampaign) -> list[Trial]:
    """Every trial of the campaign's grid x samples x modes (bisection cells: the cell
    without the bisected field, see `bisection_cells`), each validated; InputError on
    the first bad one, before anything runs."""
    campaign = loaded.campaign
    grid = []
    for i, axis in enumerate(campaign.grid):
        where = f"grid[{i}]"
        keys, kind = parse_path(axis.field, where)
        values = _grid_values(axis, where)
        if isinstance(values, str):
            raise InputError(f"{where} ({axis.field}): {values} draws belong under "
                             f"samples.axes; a grid axis takes values, texts or "
                             f"linspace")
        values = [_coerce(v, kind, axis.field) for v in values]
        for v in values:
            check_value(v, kind, axis.field)
        grid.append((axis.field, keys, values))
    draws = _sample_draws(campaign.samples)
    gait_fields_set = set(loaded.gait_fields_set)
    for axis in [*campaign.grid, *campaign.samples.axes]:
        if axis.field.startswith("gait."):
            gait_fields_set.add(axis.field.split(".")[1])
    if campaign.bisect is not None and campaign.bisect.field.startswith("gait."):
        gait_fields_set.add(campaign.bisect.field.split(".")[1])
    own_gaits = {}
    trials = []
    seen = set()
    for combination in itertools.product(*[values for _, _, values in grid]):
        for draw in draws:
            for mode in campaign.feedforward_only:
                settings = [(name, keys, value) for (name, keys, _), value
                            in zip(grid, combination)]
                settings += [(name, keys, value) for name, (keys, value) in draw.items()]
                parameters = {name: value for name, _, value in settings}
                if len(campaign.feedforward_only) > 1:
                    parameters[FEEDFORWARD_ONLY] = mode
                data = _with_settings(copy.deepcopy(loaded.base), settings)
                trial_gait_fields = gait_fields_set
                overrides = loaded.per_robot.get(_robot_of(data))
                if overrides:  # over the base, under the axes
                    data = _with_settings(_merge(loaded.base, overrides), settings)
                    trial_gait_fields = gait_fields_set | set(overrides.get("gait") or {})
                _with_the_robots_own_gait(data, trial_gait_fields, own_gaits)
                trial = Trial(scenario=data, feedforward_only=mode,
                              parameters=parameters)
                if trial.trial_id in seen:
                    continue
                seen.add(trial.trial_id)
                trials.append(trial)
    walked = {_robot_of(t.scenario) for t in trials}
    for robot in loaded.per_robot:
        if robot not in walked:
            raise InputError(f"per_robot.{robot}: no trial of the campaign walks robot "
                             f"{robot!r} (its trials walk {', '.join(sorted(walked))})")
    with _robot_descriptions_loaded_once():
        for trial in trials:
            where = ", ".join(f"{k} = {v!r}" for k, v in trial.parameters.items())
            scenario_from_mapping(trial.scenario, f"trial ({where or 'base'})")
        if campaign.bisect is not None:
            _check_bisection(campaign.bisect, trials)
    return trials


@contextlib.contextmanager
def _robot_descriptions_loaded_once():
    """While validating a campaign's trials, each robot description file is read once
    (Scenario.validate reads it for every trial otherwise: most of the check's time,
    and a bad campaign must be refused within seconds)."""
    original = Scenario.robot_description
    loaded = {}

    def robot_description(self):
        key = self.robot.description
        if key not in loaded:
            loaded[key] = original(self)
        return loaded[key]

    Scenario.robot_description = robot_description
    try:
        yield
    finally:
        Scenario.robot_description = original


def _sample_draws(samples: Samples) -> list[dict]:
    """count draws {field: (keys, value)} of the random axes ([{}] without any)."""
    if not samples.axes:
        if samples.count:
            raise InputError(f"samples.count = {samples.count}: samples.axes is empty")
        return [{}]
    if samples.count < 1:
        raise InputError(f"samples.count = {samples.count!r}: must be >= 1 with "
                         f"samples.axes")
    rng = np.random.default_rng(samples.seed)
    columns = {}
    for i, axis in enumerate(samples.axes):
        where = f"samples.axes[{i}]"
        keys, kind = parse_path(axis.field, where)
        mode = _grid_values(axis, where)
        if mode == "uniform":
            low, high = (axis.uniform + [math.nan])[:2]
            if len(axis.uniform) != 2 or not low <= high:
                raise InputError(f"{where}.uniform = {axis.uniform!r}: must be [low, "
                                 f"high] with low <= high")
            column = rng.uniform(low, high, samples.count)
        elif mode == "normal":
            if len(axis.normal) != 2 or not axis.normal[1] >= 0:
                raise InputError(f"{where}.normal = {axis.normal!r}: must be [mean, "
                                 f"standard deviation >= 0]")
            column = rng.normal(axis.normal[0], axis.normal[1], samples.count)
        else:
            raise InputError(f"{where} ({axis.field}): a random axis takes uniform or "
                             f"normal, not {mode and 'a list of values'}")
        if kind is int:
            column = np.round(column)
        columns[axis.field] = (keys, [_coerce(float(v), kind, axis.field)
                                      for v in column])
    return [{name: (keys, values[k]) for name, (keys, values) in columns.items()}
            for k in range(samples.count)]


def _check_bisection(bisect: Bisection, trials: list[Trial]) -> None:
    keys, kind = parse_path(bisect.field, "bisect")
    if kind is not float:
        raise InputError(f"bisect.field = {bisect.field!r}: must name a number field")
    if not (math.isfinite(bisect.low) and math.isfinite(bisect.high)
            and bisect.low < bisect.high):
        raise InputError(f"bisect: low = {bisect.low!r}, high = {bisect.high!r}: must "
                         f"be finite with low < high")
    if not (math.isfinite(bisect.tolerance) and bisect.tolerance > 0):
        raise InputError(f"bisect.tolerance = {bisect.tolerance!r}: must be > 0")
    for trial in trials:
        if bisect.field in trial.parameters:
            raise InputError(f"bisect.field = {bisect.field!r} is also a grid or "
                             f"sample axis: bisect over a field no axis sets")
        for value in (bisect.low, bisect.high):
            data = copy.deepcopy(trial.scenario)
            set_path(data, keys, value, bisect.field)
            scenario_from_mapping(data, f"bisect {bisect.field} = {value!r}")


def with_value(trial: Trial, path: str, value: float) -> Trial:
    """`trial` with the field at `path` set to `value` (a bisection's probe)."""
    keys, kind = parse_path(path, "bisect")
    data = copy.deepcopy(trial.scenario)
    set_path(data, keys, _coerce(value, kind, path), path)
    return Trial(scenario=data, feedforward_only=trial.feedforward_only,
                 parameters={**trial.parameters, path: value})
