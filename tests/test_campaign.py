"""Campaign files: loading, expansion into trials, trial identity, bisection cells."""

import re
from pathlib import Path

import pytest

from drake_walk.common.errors import InputError
from drake_walk.common.paths import scenarios_dir
from drake_walk.studies.sweep.campaign import expand_trials, load_campaign, trial_id
from drake_walk.studies.sweep.engine import BisectionCell, make_cells


def _load(tmp_path, text):
    path = tmp_path / "campaign.yaml"
    path.write_text(text)
    return load_campaign(path)


def test_a_grid_is_every_combination_with_values_at_their_dotted_paths(tmp_path):
    loaded = _load(tmp_path, """
grid:
  - field: gait.step_period
    values: [0.8, 1.0]
  - field: controller.k_p[1]
    linspace: [1.0, 2.0, 3]
  - field: walk.steps
    values: [2, 3]
feedforward_only: [false, true]
""")
    trials = expand_trials(loaded)
    assert len(trials) == 2 * 3 * 2 * 2
    first = trials[0]
    assert first.scenario["gait"]["step_period"] == 0.8
    assert first.scenario["controller"]["k_p"] == [3.0, 1.0]  # x kept, y set
    assert first.scenario["walk"]["steps"] == 2 and isinstance(
        first.scenario["walk"]["steps"], int)
    assert {t.feedforward_only for t in trials} == {False, True}
    assert len({t.trial_id for t in trials}) == len(trials)
    assert set(first.parameters) == {"gait.step_period", "controller.k_p[1]",
                                     "walk.steps", "feedforward_only"}


def test_the_trial_id_is_the_hash_of_the_parameters_whatever_the_campaign(tmp_path):
    a = expand_trials(_load(tmp_path, """
grid:
  - field: gait.step_period
    values: [0.8, 1.0]
"""))
    b = expand_trials(_load(tmp_path, """
scenario:
  gait: {step_period: 1.0}
"""))
    assert a[1].trial_id == b[0].trial_id
    assert a[0].trial_id != a[1].trial_id
    assert trial_id(a[1].scenario, True) != a[1].trial_id


def test_a_robot_axis_gives_each_trial_its_robots_own_gait(tmp_path):
    from drake_walk.config.scenario import default_scenario

    trials = expand_trials(_load(tmp_path, """
scenario:
  gait: {half_step_length: 0.05}
grid:
  - field: robot.description
    texts: [humanoid, g1, jvrc1]
  - field: gait.step_period
    values: [1.2]
"""))
    for trial in trials:
        robot = trial.parameters["robot.description"]
        own = default_scenario(robot).gait
        gait = trial.scenario["gait"]
        # What the campaign sets, inline or by an axis, stays; the rest is the robot's.
        assert gait["half_step_length"] == 0.05 and gait["step_period"] == 1.2
        assert gait["com_height"] == own.com_height
        assert gait["half_step_width"] == own.half_step_width
    assert len({t.scenario["gait"]["com_height"] for t in trials}) == 3


def test_per_robot_overrides_go_over_the_base_and_under_the_axes(tmp_path):
    trials = expand_trials(_load(tmp_path, """
scenario:
  gait: {half_step_length: 0.125}
grid:
  - field: robot.description
    texts: [humanoid, g1]
  - field: gait.step_period
    values: [1.2]
per_robot:
  g1: {gait: {com_height: 0.6, step_period: 0.9}, walk: {steps: 3}}
"""))
    by_robot = {t.parameters["robot.description"]: t.scenario for t in trials}
    assert by_robot["g1"]["gait"]["com_height"] == 0.6  # the override
    assert by_robot["g1"]["gait"]["step_period"] == 1.2  # the axis wins
    assert by_robot["g1"]["walk"]["steps"] == 3
    assert by_robot["g1"]["gait"]["half_step_length"] == 0.125  # the base
    assert by_robot["humanoid"]["gait"]["com_height"] == 0.687  # its own
    assert by_robot["humanoid"]["walk"]["steps"] == 10


@pytest.mark.parametrize("text, expected", [
    ("per_robot:\n  g1: {gait: {height: 0.6}}\n", "unknown campaign field "
     "'per_robot.g1.gait.height'"),
    ("per_robot:\n  g1: {gait: {com_height: 0.6}}\n", "per_robot.g1: no trial of the "
     "campaign walks robot 'g1' (its trials walk humanoid)"),
])
def test_bad_per_robot_overrides_are_refused(tmp_path, text, expected):
    with pytest.raises(InputError, match=re.escape(expected)):
        expand_trials(_load(tmp_path, text))


def test_random_samples_are_drawn_from_the_seed(tmp_path):
    text = """
samples:
  count: 5
  seed: {seed}
  axes:
    - field: walk.push.direction_degrees
      uniform: [0.0, 360.0]
    - field: model_error.seed
      uniform: [0, 1000]
"""
    first = expand_trials(_load(tmp_path, text.format(seed=1)))
    again = expand_trials(_load(tmp_path, text.format(seed=1)))
    other = expand_trials(_load(tmp_path, text.format(seed=2)))
    assert len(first) == 5
    assert [t.trial_id for t in first] == [t.trial_id for t in again]
    assert [t.trial_id for t in first] != [t.trial_id for t in other]
    directions = [t.scenario["walk"]["push"]["direction_degrees"] for t in first]
    assert all(0 <= d <= 360 for d in directions) and len(set(directions)) == 5
    assert all(isinstance(t.scenario["model_error"]["seed"], int) for t in first)


def test_a_base_scenario_by_name_or_file_under_inline_overrides(tmp_path):
    loaded = _load(tmp_path, """
base_scenario: lateral_push
scenario:
  walk: {steps: 4}
""")
    (trial,) = expand_trials(loaded)
    assert trial.scenario["walk"]["push"]["force"] == 200.0  # from lateral_push.yaml
    assert trial.scenario["walk"]["steps"] == 4
    assert (scenarios_dir() / "lateral_push.yaml").is_file()


@pytest.mark.parametrize("text, expected", [
    ("grid:\n  - field: gait.step_perod\n    values: [1.0]\n", "no scenario field"),
    ("grid:\n  - field: gait\n    values: [1.0]\n", "names a group of fields"),
    ("grid:\n  - field: gait.step_period[0]\n    values: [1.0]\n", "takes no index"),
    ("grid:\n  - field: controller.k_p[2]\n    values: [1.0]\n", "out of the list"),
    ("grid:\n  - field: walk.steps\n    values: [1.5]\n", "whole number"),
    ("grid:\n  - field: gait.step_period\n    values: [1.0]\n    texts: [a]\n",
     "exactly one of"),
    ("grid:\n  - field: gait.step_period\n    uniform: [0.8, 1.0]\n",
     "belong under samples.axes"),
    ("samples:\n  count: 0\n  axes:\n    - field: gait.step_period\n"
     "      uniform: [0.8, 1.0]\n", "samples.count"),
    ("grid:\n  - field: model_error.mass_scale\n    values: [0.1, 1.5]\n",
     "model_error.mass_scale"),
    ("bisect: {field: walk.push.force, low: 10.0, high: 5.0}\n", "low < high"),
    ("bisect: {field: walk.push.force, low: 0.0, high: 100.0}\n"
     "grid:\n  - field: walk.push.force\n    values: [1.0]\n", "also a grid"),
])
def test_bad_campaigns_are_refused_naming_the_field(tmp_path, text, expected):
    with pytest.raises(InputError, match=expected):
        make_cells(_load(tmp_path, text))


class _Cell:
    """Feeds a bisection cell rows from a survival threshold."""

    def __init__(self, cell, threshold):
        self.cell, self.threshold = cell, threshold

    def run(self):
        values = []
        while (trial := self.cell.next_trial()) is not None:
            force = trial.scenario["walk"]["push"]["force"]
            values.append(force)
            self.cell.record(trial, {"survived": force <= self.threshold,
                                     "outcome": "completed"})
        return values


def test_a_bisection_cell_finds_the_largest_survived_value_to_its_tolerance(tmp_path):
    (cell,) = make_cells(_load(tmp_path, """
bisect: {field: walk.push.force, low: 0.0, high: 400.0, tolerance: 5.0}
"""))
    assert isinstance(cell, BisectionCell)
    assert cell.trials_left() == 1 + 7  # high, then ceil(log2(400 / 5)) midpoints
    values = _Cell(cell, threshold=137.0).run()
    assert values[:3] == [400.0, 200.0, 100.0] and len(values) == 8
    result = cell.result()
    largest = result["largest_survived.walk.push.force"]
    assert largest <= 137.0 < largest + 5.0
    assert result["first_failure"] - largest <= 5.0 and not result["censored_at_high"]


def test_a_bisection_cell_that_survives_high_stops_there(tmp_path):
    (cell,) = make_cells(_load(tmp_path, """
bisect: {field: walk.push.force, low: 0.0, high: 400.0, tolerance: 5.0}
"""))
    assert _Cell(cell, threshold=1000.0).run() == [400.0]
    assert cell.result()["censored_at_high"] and cell.trials_left() == 0


SHIPPED = sorted((Path(__file__).resolve().parent.parent / "drake_walk" / "config" / "campaigns"
                  ).glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_campaign_is_valid(path):
    cells = make_cells(load_campaign(path))
    assert cells and all(cell.trials_left() >= 1 for cell in cells)
