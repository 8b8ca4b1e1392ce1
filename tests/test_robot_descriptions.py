"""Robot descriptions: loading, checking against the model, and what the core takes
from them (the scenario's defaults, the servo gains, the CLI's --robot)."""

import copy
import subprocess
import sys

import pytest
from humanoid_model import HUMANOID
from pydrake.common.yaml import yaml_dump_typed

from drake_walk.cli import main
from drake_walk.common.errors import InputError
from drake_walk.robots import (
    bundled_robots,
    description_from_yaml,
    description_yaml,
    load_robot_description,
    make_robot_plant,
)
from drake_walk.config.scenario import default_scenario, load_scenario


def _write(tmp_path, description, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(yaml_dump_typed(description))
    return str(path)


def test_the_humanoid_is_bundled_and_default():
    assert "humanoid" in bundled_robots()
    scenario = load_scenario()
    assert scenario.robot.description == "humanoid"
    assert scenario.gait == HUMANOID.gait  # the paper's Sec. VI gait
    assert scenario.servo_gains() == HUMANOID.servos


def test_a_description_survives_its_log_form():
    assert description_from_yaml(description_yaml(HUMANOID)) == HUMANOID


def test_a_scenario_takes_the_gait_and_servos_of_its_robot(tmp_path):
    robot = copy.deepcopy(HUMANOID)
    robot.name = "slow_humanoid"
    robot.gait.step_period = 1.2
    robot.servos.leg_kp = 12345.0
    path = _write(tmp_path, robot)
    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text(f"robot: {{description: {path}}}\ngait: {{half_step_length: 0.05}}\n")
    scenario = load_scenario(scenario_file)
    assert scenario.gait.step_period == 1.2  # the robot's
    assert scenario.gait.half_step_length == 0.05  # the scenario's own
    assert scenario.servo_gains().leg_kp == 12345.0
    assert default_scenario(path).gait.step_period == 1.2
    # One servo gain set in the scenario: the robot's others stay.
    scenario_file.write_text(f"robot: {{description: {path}, servos: {{arm_kp: 5.0}}}}\n")
    servos = load_scenario(scenario_file).servo_gains()
    assert (servos.arm_kp, servos.leg_kp, servos.leg_kd) == (5.0, 12345.0, robot.servos.leg_kd)
    # The CLI's --robot replaces the file's robot.
    assert load_scenario(scenario_file, robot="humanoid").gait.step_period == 1.0


def _broken(tmp_path, change):
    robot = copy.deepcopy(HUMANOID)
    change(robot)
    return _write(tmp_path, robot)


BROKEN = {
    "wrong joint": (lambda r: r.legs[0].joints.__setitem__(3, "left_knie"),
                    "legs[0].joints: joint 'left_knie'"),
    "not a chain": (lambda r: r.legs[0].joints.reverse(), "legs[0].joints"),
    "leg of the other side": (lambda r: setattr(r.legs[0], "joints",
                                                list(HUMANOID.legs[1].joints)),
                              "legs[0].joints"),
    "missing sole frame": (lambda r: setattr(r.legs[1].sole, "frame", "right_soul"),
                           "legs[1]: frame 'right_soul'"),
    "wrong body center": (lambda r: setattr(r, "body_center", "torso_link"),
                          "body_center = 'torso_link'"),
    "sole body": (lambda r: (setattr(r.legs[0].sole, "frame", ""),
                             setattr(r.legs[0].sole, "body", "left_fut")),
                  "body 'left_fut'"),
    "arm nominal size": (lambda r: r.arms[0].nominal_positions.pop(),
                         "arms[0].nominal_positions"),
    "one leg": (lambda r: r.legs.pop(), "exactly two"),
    "held joint": (lambda r: r.held_joints.update(neck=0.0), "held_joints: joint 'neck'"),
}


@pytest.mark.parametrize("change, message", BROKEN.values(), ids=BROKEN.keys())
def test_a_broken_description_is_refused_naming_the_field(tmp_path, change, message):
    path = _broken(tmp_path, change)
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        make_robot_plant(load_robot_description(path))


def test_a_broken_description_is_one_line_and_exit_2(tmp_path, capfd):
    path = _broken(tmp_path, BROKEN["wrong joint"][0])
    out = tmp_path / "out"
    code = main(["walk", "--robot", path, "--steps", "1", "--no-replay", "--out",
                 str(out)])
    err = capfd.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "left_knie" in err and "legs[0].joints" in err
    assert not out.exists()


def test_an_unknown_robot_is_one_line_and_exit_2(tmp_path, capfd):
    code = main(["plan", "--robot", "asimo", "--out", str(tmp_path / "plan")])
    err = capfd.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert "--robot 'asimo'" in err and "humanoid" in err


def test_robots_lists_every_bundled_robot():
    result = subprocess.run([sys.executable, "-m", "drake_walk.cli", "robots"],
                            capture_output=True, text=True, check=True)
    for name in bundled_robots():
        assert f"| {name} |" in result.stdout
    assert "67.68 kg" in result.stdout  # the humanoid's mass, measured on its model


def test_the_robots_guide_shows_the_g1_description_as_it_is():
    """The robots guide's example description is G1's bundled file, verbatim."""
    from drake_walk.common.paths import models_dir

    readme = (models_dir().parent / "docs" / "robots.md").read_text()
    g1_file = (models_dir() / "g1" / "robot.yaml").read_text()
    assert f"```yaml\n{g1_file}```" in readme


@pytest.mark.parametrize("robot", ["g1", "talos", "jvrc1"])
def test_the_new_robots_are_bundled_with_their_packages(robot):
    description = load_robot_description(robot)
    assert robot in bundled_robots()
    assert description.packages and all(p.distribution for p in description.packages)
    assert all(leg.sole.contact_sphere_radius > 0 for leg in description.legs)
    assert all(len(arm.joints) == 7 for arm in description.arms)
    assert not description.self_collision


def test_a_package_that_is_not_installed_is_refused_naming_the_field(tmp_path):
    robot = load_robot_description("jvrc1")
    robot.packages[0].distribution = "jvrc-descripton"
    with pytest.raises(InputError, match=r"packages\[0\].*'jvrc-descripton' is not "
                                         r"installed"):
        make_robot_plant(load_robot_description(_write(tmp_path, robot)))
