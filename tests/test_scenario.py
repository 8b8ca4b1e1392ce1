"""Scenarios: the paper's defaults, YAML loading, and errors that name the bad field."""

import copy

import pytest
from humanoid_model import DANCE_WAVES

from drake_walk.planning.gait_plan import make_footstep_plan
from drake_walk.builders.simulation import scenario_text
from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import natural_frequency
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.scenario import Scenario, load_scenario

# The paper's Sec. VI values (NOTES.md, "The paper's experiment").
PAPER_GAIT = dict(step_period=1.0, double_support_change_time=0.1, half_step_width=0.09,
                  half_step_length=0.1, com_height=0.687)
PAPER_K_P = [3.0, 1.8]
PAPER_K_C = [6.6, 3.8]


def _write(tmp_path, text, name="scenario.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _assert_paper_defaults(scenario: Scenario):
    for name, value in PAPER_GAIT.items():
        assert getattr(scenario.gait, name) == value, f"gait.{name}"
    assert scenario.controller.k_p == PAPER_K_P
    assert scenario.controller.k_c == PAPER_K_C


def test_defaults_are_the_papers():
    scenario = Scenario()
    _assert_paper_defaults(scenario)
    # omega_n = sqrt(9.81 / 0.687) = 3.78 rad/s, and the practical gain conditions of
    # Remark 1 (NOTES.md): k_c > omega_n > k_p > 0 on both axes.
    omega_n = natural_frequency(scenario.gait.com_height)
    assert omega_n == pytest.approx(3.78, abs=5e-3)
    for k_p, k_c in zip(scenario.controller.k_p, scenario.controller.k_c):
        assert 0 < k_p < omega_n < k_c
    scenario.validate()


def test_load_scenario_without_a_file_gives_the_defaults():
    assert scenario_text(load_scenario(None)) == scenario_text(Scenario())


def test_bundled_paper_scenario_loads_to_the_defaults():
    path = scenarios_dir() / "paper.yaml"
    scenario = load_scenario(path)
    _assert_paper_defaults(scenario)
    assert scenario_text(scenario) == scenario_text(Scenario())


def test_gait_keys_load(tmp_path):
    path = _write(tmp_path, """\
gait:
  step_period: 1.2
  double_support_change_time: 0.15
  half_step_width: 0.1
  half_step_length: 0.12
  com_height: 0.7
controller:
  k_p: [2.0, 1.5]
  k_c: [7.0, 4.0]
""")
    scenario = load_scenario(path)
    assert scenario.gait.step_period == 1.2
    assert scenario.gait.double_support_change_time == 0.15
    assert scenario.gait.half_step_width == 0.1
    assert scenario.gait.half_step_length == 0.12
    assert scenario.gait.com_height == 0.7
    assert scenario.controller.k_p == [2.0, 1.5]
    assert scenario.controller.k_c == [7.0, 4.0]
    # What the file does not name keeps its default.
    assert scenario.walk.steps == Scenario().walk.steps


def test_a_partial_file_only_overrides_what_it_names(tmp_path):
    scenario = load_scenario(_write(tmp_path, "gait:\n  half_step_length: 0.05\n"))
    assert scenario.gait.half_step_length == 0.05
    assert scenario.gait.step_period == PAPER_GAIT["step_period"]
    assert scenario.gait.com_height == PAPER_GAIT["com_height"]


def test_a_dumped_scenario_loads_back_unchanged(tmp_path):
    scenario = Scenario()
    scenario.gait.half_step_length = 0.08
    scenario.walk.steps = 4
    scenario.dance.waves = copy.deepcopy(DANCE_WAVES[:1])  # an explicit dance
    text = scenario_text(scenario)
    assert scenario_text(load_scenario(_write(tmp_path, text))) == text


def test_explicit_footsteps_load_and_make_the_plan(tmp_path):
    scenario = load_scenario(_write(tmp_path, """\
walk:
  footsteps:
    - {side: left, x: 0.1, y: 0.09, yaw: 0.0}
    - {side: right, x: 0.3, y: -0.09}
    - {side: left, x: 0.3, y: 0.09}
"""))
    plan = make_footstep_plan(scenario)
    assert [(int(s.side), s.x, s.y, s.yaw) for s in plan.steps] == [
        (0, 0.1, 0.09, 0.0), (1, 0.3, -0.09, 0.0), (0, 0.3, 0.09, 0.0)]


# Each bad file, and a piece of text its error must contain: the field's full name.
BAD_FIELDS = {
    "t_d zero": ("gait:\n  double_support_change_time: 0.0\n",
                 "gait.double_support_change_time"),
    "t_d negative": ("gait:\n  double_support_change_time: -0.1\n",
                     "gait.double_support_change_time"),
    "t_d = T/2": ("gait:\n  double_support_change_time: 0.5\n",
                  "gait.double_support_change_time"),
    "t_d > T/2": ("gait:\n  step_period: 0.4\n  double_support_change_time: 0.25\n",
                  "gait.double_support_change_time"),
    "T zero": ("gait:\n  step_period: 0.0\n", "gait.step_period"),
    "T negative": ("gait:\n  step_period: -1.0\n", "gait.step_period"),
    "T nan": ("gait:\n  step_period: .nan\n", "gait.step_period"),
    "c_z zero": ("gait:\n  com_height: 0.0\n", "gait.com_height"),
    "c_z negative": ("gait:\n  com_height: -0.687\n", "gait.com_height"),
    "T infinite": ("gait:\n  step_period: .inf\n", "gait.step_period"),
    "c_z infinite": ("gait:\n  com_height: .inf\n", "gait.com_height"),
    "A infinite": ("gait:\n  half_step_width: .inf\n", "gait.half_step_width"),
    "B infinite": ("gait:\n  half_step_length: .inf\n", "gait.half_step_length"),
    "A negative": ("gait:\n  half_step_width: -0.01\n", "gait.half_step_width"),
    "k_p one gain": ("controller:\n  k_p: [3.0]\n", "controller.k_p"),
    "unknown top-level": ("gaits:\n  step_period: 1.0\n", "gaits"),
    "unknown nested": ("gait:\n  step_periods: 1.0\n", "gait.step_periods"),
    "unknown in a drake config": ("plant:\n  time_stepp: 0.001\n", "plant.time_stepp"),
    "unknown in a footstep": (
        "walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09, heading: 0}\n",
        "walk.footsteps[0].heading"),
    "footsteps not a list": ("walk:\n  footsteps: 3\n", "walk.footsteps"),
    "footstep not a mapping": ("walk:\n  footsteps:\n    - [left, 0.1, 0.09, 0]\n",
                               "walk.footsteps[0]"),
    "footstep bad side": ("walk:\n  footsteps:\n    - {side: middle, x: 0.1, y: 0.09}\n",
                          "walk.footsteps[0].side"),
    "steps not an integer": ("walk:\n  steps: 2.5\n", "steps"),
    "number as text": ("gait:\n  step_period: fast\n", "step_period"),
}


@pytest.mark.parametrize("text, field", BAD_FIELDS.values(), ids=BAD_FIELDS.keys())
def test_bad_input_names_the_field(tmp_path, text, field):
    with pytest.raises(InputError) as error:
        load_scenario(_write(tmp_path, text))
    message = str(error.value)
    assert field in message
    assert "\n" not in message  # the CLI prints it as one line


def test_a_negative_half_step_length_walks_backwards(tmp_path):
    # B < 0 is a backward walk (the ZMP/CoM plan is exact for any footsteps).
    scenario = load_scenario(_write(tmp_path, "gait:\n  half_step_length: -0.1\n"))
    assert scenario.gait.half_step_length == -0.1


def test_unknown_field_error_lists_the_valid_ones(tmp_path):
    with pytest.raises(InputError, match="step_period") as error:
        load_scenario(_write(tmp_path, "gait:\n  step_periods: 1.0\n"))
    assert "half_step_length" in str(error.value)


def test_non_alternating_footsteps_fail_when_the_scenario_loads(tmp_path):
    # Refused at load (every command alike), named as the user wrote it.
    with pytest.raises(InputError, match="alternate") as error:
        load_scenario(_write(tmp_path, """\
walk:
  footsteps:
    - {side: left, x: 0.1, y: 0.09}
    - {side: left, x: 0.3, y: 0.09}
"""))
    assert "walk.footsteps[1].side = 'left'" in str(error.value)


def test_missing_file(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(InputError, match="does not exist") as error:
        load_scenario(missing)
    assert str(missing) in str(error.value)


def test_a_folder_is_not_a_scenario_file(tmp_path):
    with pytest.raises(InputError, match="not a file"):
        load_scenario(tmp_path)


@pytest.mark.parametrize("text", ["gait: [1, 2\n  : }\n", "\tgait: {\n"])
def test_not_yaml(tmp_path, text):
    path = _write(tmp_path, text)
    with pytest.raises(InputError, match="not valid YAML") as error:
        load_scenario(path)
    assert str(path) in str(error.value)


@pytest.mark.parametrize("text", ["- 1\n- 2\n", "just words\n"])
def test_yaml_that_is_not_a_mapping(tmp_path, text):
    with pytest.raises(InputError, match="mapping"):
        load_scenario(_write(tmp_path, text))


def test_an_empty_file_is_the_defaults(tmp_path):
    assert scenario_text(load_scenario(_write(tmp_path, ""))) == scenario_text(Scenario())


def test_validate_checks_the_whole_scenario():
    scenario = Scenario()
    scenario.control_period = scenario.plant.time_step / 2
    with pytest.raises(InputError, match="control_period"):
        scenario.validate()
    scenario = Scenario()
    scenario.plant.time_step = 0.0
    with pytest.raises(InputError, match="plant.time_step"):
        scenario.validate()
