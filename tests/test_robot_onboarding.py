"""A robot from its model alone: `drake-walk robots check` and `robots new`.

The synthetic robots are the bundled humanoid's URDF changed in tmp_path the ways a
new user's model goes wrong (a root link turned x backward, a collision box below the
sole, a weak knee; no floating base, one leg, a 5-joint leg, a foot without collision
geometry); `check` must name each, and `new` must refuse the ones it cannot draft.
"""

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from drake_walk.cli import main
from drake_walk.common.paths import models_dir
from drake_walk.robots import bundled_robots, load_robot_description
from drake_walk.robots.checks import check_robot
from drake_walk.robots.drafting import find_installed_package

HUMANOID = models_dir() / "humanoid"
ET.register_namespace("drake", "http://drake.mit.edu")


def humanoid_urdf() -> ET.ElementTree:
    return ET.parse(HUMANOID / "humanoid.urdf")


def write_urdf(tmp_path: Path, tree: ET.ElementTree, name: str = "robot") -> Path:
    path = tmp_path / f"{name}.urdf"
    tree.write(path, xml_declaration=True, encoding="unicode")
    return path


def write_description(tmp_path: Path, model: Path, body_center: str = "pelvis") -> Path:
    """The humanoid's own description, on another model file."""
    text = (HUMANOID / "robot.yaml").read_text()
    text = text.replace("model: package://drake_walk_models/humanoid/humanoid.urdf",
                        f"model: {model}")
    text = text.replace("body_center: pelvis", f"body_center: {body_center}")
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return path


def joint(tree, name):
    return next(j for j in tree.getroot().iter("joint") if j.get("name") == name)


def link(tree, name):
    return next(k for k in tree.getroot().iter("link") if k.get("name") == name)


def x_backward_root(tree):
    """A root link 'base' turned half a turn about z: x backward, y right."""
    root = tree.getroot()
    base = ET.Element("link", name="base")
    weld = ET.Element("joint", name="base_to_pelvis", type="fixed")
    ET.SubElement(weld, "parent", link="base")
    ET.SubElement(weld, "child", link="pelvis")
    ET.SubElement(weld, "origin", xyz="0 0 0", rpy="0 0 3.141592653589793")
    root.insert(0, weld)
    root.insert(0, base)
    return tree


def box_below_sole(tree, depth: float = 0.01):
    """A toe link welded to the left foot whose collision box reaches `depth` [m] below
    the sole plane (the sole frame is 0.09 m below the foot's origin)."""
    root = tree.getroot()
    toe = ET.SubElement(root, "link", name="left_toe")
    collision = ET.SubElement(toe, "collision", name="left_toe_box")
    ET.SubElement(collision, "origin", xyz="0 0 0", rpy="0 0 0")
    geometry = ET.SubElement(collision, "geometry")
    ET.SubElement(geometry, "box", size="0.04 0.1 0.02")
    weld = ET.SubElement(root, "joint", name="left_toe_weld", type="fixed")
    ET.SubElement(weld, "parent", link="left_foot")
    ET.SubElement(weld, "child", link="left_toe")
    ET.SubElement(weld, "origin", xyz=f"0.13 0 {-0.09 - depth + 0.01}", rpy="0 0 0")
    return tree


def weak_knee(tree, effort: float = 40.0):
    joint(tree, "left_knee").find("limit").set("effort", str(effort))
    return tree


def problems_of(tmp_path, tree, body_center="pelvis"):
    model = write_urdf(tmp_path, tree)
    report = check_robot(load_robot_description(str(write_description(
        tmp_path, model, body_center))))
    return report


# ------------------------------------------------------------------------------- check

@pytest.mark.parametrize("robot", sorted(bundled_robots()))
def test_check_passes_every_bundled_robot(robot):
    report = check_robot(load_robot_description(robot))
    assert report.problems == []
    figures = report.figures
    assert figures["body_center_axes_deg"] == pytest.approx([0, 0, 0], abs=5)
    assert 0 < figures["static_torque_share"] < 0.7
    assert figures["resolver_min_singular_value"] > 0.05
    assert figures["leg_limit_margin_rad"] > 0.1


def test_check_passes_the_unchanged_copy(tmp_path):
    # The synthetic robots below differ from this one by what each test changes.
    assert problems_of(tmp_path, humanoid_urdf()).problems == []


def test_check_refuses_a_root_link_with_x_backward(tmp_path):
    report = problems_of(tmp_path, x_backward_root(humanoid_urdf()), body_center="base")
    assert [p.field for p in report.problems] == ["body_center"]
    message = report.problems[0].message
    assert "'base'" in message and "x axis is 180 deg" in message
    assert report.figures["body_center_axes_deg"][0] == pytest.approx(180, abs=1)


def test_check_refuses_a_sole_frame_turned_backward(tmp_path):
    text = (HUMANOID / "robot.yaml").read_text().replace(
        "sole: {frame: left_sole, length: 0.22, width: 0.12}",
        "sole: {body: left_foot, position: [0.034, 0, -0.09], rpy: [0, 0, 3.14159265],"
        " length: 0.22, width: 0.12}")
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    report = check_robot(load_robot_description(str(path)))
    assert [p.field for p in report.problems] == ["legs[0].sole"]
    assert "x axis is 180 deg" in report.problems[0].message
    assert "rpy: [0.0000, 0.0000, 0.0000]" in report.problems[0].message


def test_check_names_the_body_below_the_sole(tmp_path):
    report = problems_of(tmp_path, box_below_sole(humanoid_urdf(), depth=0.01))
    assert [p.field for p in report.problems] == ["legs[0].sole"]
    message = report.problems[0].message
    assert "body 'left_toe'" in message and "10.0 mm below the sole plane" in message


def test_check_leaves_a_box_above_the_sole_alone(tmp_path):
    assert problems_of(tmp_path, box_below_sole(humanoid_urdf(), depth=-0.005)
                       ).problems == []


def test_check_names_a_weak_knee(tmp_path):
    report = problems_of(tmp_path, weak_knee(humanoid_urdf(), effort=40.0))
    fields = {p.field for p in report.problems}
    assert fields == {"model: joint 'left_knee'"}
    assert "of its effort limit 40.0 N m" in report.problems[0].message


def test_robots_check_cli_exit_status(tmp_path, capsys):
    assert main(["robots", "check", "g1"]) == 0
    out = capsys.readouterr().out
    assert "robot 'g1': no problem found" in out and "resolver on left_leg" in out
    model = write_urdf(tmp_path, box_below_sole(weak_knee(humanoid_urdf())))
    with pytest.raises(SystemExit) as exit_:
        main(["robots", "check", str(write_description(tmp_path, model))])
    assert exit_.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2  # one per problem
    assert any("left_toe" in line for line in lines)
    assert any("left_knee" in line for line in lines)


def test_robots_and_robots_list_print_the_table(capsys):
    assert main(["robots"]) == 0
    table = capsys.readouterr().out
    assert main(["robots", "list"]) == 0
    assert capsys.readouterr().out == table
    assert "| talos |" in table


@pytest.mark.parametrize("command", ["walk", "dance"])
def test_walk_and_dance_refuse_before_simulating(tmp_path, capsys, command):
    model = write_urdf(tmp_path, weak_knee(humanoid_urdf()))
    out = tmp_path / "run"
    extra = ["--steps", "1"] if command == "walk" else ["--duration", "1"]
    status = main([command, "--robot", str(write_description(tmp_path, model)),
                   *extra, "--no-replay", "--out", str(out)])
    assert status == 2
    err = capsys.readouterr().err
    assert "joint 'left_knee'" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


# --------------------------------------------------------------------------------- new

def test_installed_packages_are_found():
    spec = find_installed_package(
        "example-robot-data", "robots/g1_description/urdf/g1_29dof_rev_1_0.urdf")
    assert spec.distribution == "example-robot-data"
    assert spec.path == "cmeel.prefix/share/example-robot-data"
    assert find_installed_package("no_such_package_here", "x.urdf") is None


def test_new_drafts_the_humanoid(tmp_path, capsys):
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(HUMANOID / "humanoid.urdf"), "--out", str(out)]) == 0
    assert "no problem found" in capsys.readouterr().out
    drafted = load_robot_description(str(out))
    hand = load_robot_description("humanoid")
    assert [leg.joints for leg in drafted.legs] == [leg.joints for leg in hand.legs]
    assert [arm.joints for arm in drafted.arms] == [arm.joints for arm in hand.arms]
    assert [arm.mirror_signs for arm in drafted.arms] == [
        arm.mirror_signs for arm in hand.arms]
    for leg in drafted.legs:  # the sole: the face under the corner spheres
        assert (leg.sole.length, leg.sole.width) == (0.22, 0.12)
        assert leg.sole.position == pytest.approx([0.034, 0.0, -0.09], abs=1e-4)
    # The paper's ratio on the paper's robot gives the paper's CoM height.
    assert drafted.nominal_com_height == pytest.approx(0.687, abs=1e-3)
    text = out.read_text()
    for key in ("nominal_com_height:", "half_step_length:", "leg_kp:", "length:"):
        line = next(line for line in text.splitlines() if line.strip().startswith(key))
        assert "#" in line, f"{key} has no comment saying where it came from"


@pytest.mark.parametrize("robot", ["g1", "talos", "jvrc1"])
def test_new_drafts_each_bundled_model(tmp_path, robot):
    hand = load_robot_description(robot)
    from drake_walk.robots import make_robot_plant
    _, handle = make_robot_plant(hand)
    out = tmp_path / f"{robot}.yaml"
    assert main(["robots", "new", handle.model_file, "--out", str(out)]) == 0
    drafted = load_robot_description(str(out))
    assert {n for leg in drafted.legs for n in leg.joints} == {
        n for leg in hand.legs for n in leg.joints}
    assert [set(arm.joints) for arm in drafted.arms] == [set(arm.joints)
                                                         for arm in hand.arms]
    assert check_robot(drafted).problems == []
    for d, h in zip(drafted.legs, hand.legs):
        assert d.sole.length == pytest.approx(h.sole.length, abs=0.011)


def test_new_drafted_humanoid_walks(tmp_path):
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(HUMANOID / "humanoid.urdf"), "--out", str(out)]) == 0
    import json
    run = tmp_path / "walk"
    assert main(["walk", "--robot", str(out), "--steps", "4", "--no-replay",
                 "--out", str(run)]) == 0
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["steps_completed"] == 4 and not metrics["fell"]


def test_new_turns_a_root_link_with_x_backward(tmp_path, capsys):
    model = write_urdf(tmp_path, x_backward_root(humanoid_urdf()), "backward")
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(model), "--out", str(out)]) == 0
    assert "no problem found" in capsys.readouterr().out
    turned = tmp_path / "drafted.drake_walk.urdf"
    assert turned.is_file()
    drafted = load_robot_description(str(out))
    assert drafted.body_center == "drake_walk_body_center"
    assert Path(drafted.model) == turned.resolve()
    assert [leg.joints[0] for leg in drafted.legs] == ["left_hip_yaw", "right_hip_yaw"]
    report = check_robot(drafted)
    assert report.figures["body_center_axes_deg"] == pytest.approx([0, 0, 0], abs=1e-3)


# The hand-written descriptions' 10-step ZMP RMS errors [m] (README, tests/test_falls.py).
HAND_WRITTEN_ZMP_RMS = {"humanoid": (0.0168, 0.0152), "g1": (0.0141, 0.0169),
                        "talos": (0.0194, 0.0179), "jvrc1": (0.0167, 0.0173)}


@pytest.mark.slow
@pytest.mark.parametrize("robot", sorted(HAND_WRITTEN_ZMP_RMS))
def test_drafted_walks_as_well_as_the_hand_written(tmp_path, robot):
    """A drafted description lands 10 / 10 with ZMP RMS errors at most 20 % above the
    hand-written description's (docs/your-own-robot.md#measured)."""
    import json
    from drake_walk.robots import make_robot_plant
    _, handle = make_robot_plant(load_robot_description(robot))
    out = tmp_path / f"{robot}.yaml"
    assert main(["robots", "new", handle.model_file, "--out", str(out)]) == 0
    run = tmp_path / "walk"
    assert main(["walk", "--robot", str(out), "--steps", "10", "--no-replay",
                 "--out", str(run)]) == 0
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["steps_completed"] == 10 and not metrics["fell"]
    for drafted, hand in zip(metrics["zmp_rms_error_m"], HAND_WRITTEN_ZMP_RMS[robot]):
        assert drafted <= 1.2 * hand


def drop_right_leg(tree):
    root = tree.getroot()
    names = {"right_hip_yaw_link", "right_hip_roll_link", "right_thigh", "right_shank",
             "right_ankle_link", "right_foot"}
    for element in list(root):
        name = element.get("name", "")
        child = element.find("child")
        if (element.tag == "link" and name in names) or (
                element.tag == "joint" and child is not None
                and child.get("link") in names) or (
                element.tag in ("transmission", "frame") and name.startswith(
                    ("right_hip", "right_knee", "right_ankle", "right_sole"))):
            root.remove(element)
    for group in root.iter("{http://drake.mit.edu}collision_filter_group"):
        for member in list(group):
            if member.get("link") in names:
                group.remove(member)
    return tree


def weld_to_world(tree):
    root = tree.getroot()
    root.insert(0, ET.Element("link", name="world"))
    weld = ET.SubElement(root, "joint", name="world_weld", type="fixed")
    ET.SubElement(weld, "parent", link="world")
    ET.SubElement(weld, "child", link="pelvis")
    return tree


def five_joint_legs(tree):
    root = tree.getroot()
    for name in ("left_ankle_roll", "right_ankle_roll"):
        joint(tree, name).set("type", "fixed")
        for transmission in list(root.iter("transmission")):
            if transmission.find("joint").get("name") == name:
                root.remove(transmission)
    return tree


def bare_foot(tree):
    foot = link(tree, "left_foot")
    for collision in list(foot.iter("collision")):
        foot.remove(collision)
    return tree


@pytest.mark.parametrize("change, words", [
    (weld_to_world, ["no floating base", "'pelvis'", "'world_weld'"]),
    (drop_right_leg, ["fewer than two legs", "'pelvis'"]),
    (five_joint_legs, ["has 5 joints", "needs 6 per leg"]),
    (bare_foot, ["no collision geometry under the foot", "left"]),
])
def test_new_refuses_what_it_cannot_draft(tmp_path, capsys, change, words):
    model = write_urdf(tmp_path, change(humanoid_urdf()))
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(model), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    for word in words:
        assert word in err
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == [model.name]  # nothing written


def test_new_refuses_a_bad_package_option(tmp_path, capsys):
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(HUMANOID / "humanoid.urdf"), "--package",
                 "nofolder", "--out", str(out)]) == 2
    assert "NAME=FOLDER" in capsys.readouterr().err
    assert not out.exists()


# -------------------------------------------------------------------------------- tune

def test_tune_scores_and_writes_back():
    from drake_walk.studies.tune import FAILED, check_writable, score, write_back

    fell = {"outcome": "fell", "steps_completed": 2}
    good = {"outcome": "completed", "steps_completed": 4,
            "zmp_rms_error_m": [0.012, 0.016], "servo_peak_torque_over_limit_max": 0.5}
    strained = dict(good, servo_peak_torque_over_limit_max=1.0)
    assert score(fell, 0.2) == FAILED - 2
    assert score(good, 0.2) == pytest.approx(0.02 / 0.2)
    assert score(strained, 0.2) == pytest.approx(0.1 + 10 * 0.1)
    text = ("name: r\nnominal_com_height: 0.6  # [m] drafted\ngait:\n"
            "  step_period: 1  # [s]\n  double_support_change_time: 0.1\n"
            "  half_step_length: 0.08\n  com_height: 0.6\nservos:\n  leg_kp: 1000\n"
            "  leg_kd: 10\n")
    check_writable(text, "r.yaml")
    out = write_back(text, {"step_period": 1.15, "com_height": 0.6, "leg_kp": 1600.0},
                     "best of 3")
    assert "  step_period: 1.15  # tuned (was 1): best of 3" in out
    assert "  com_height: 0.6\n" in out  # unchanged, left as written
    assert "  leg_kp: 1600  # tuned (was 1000): best of 3" in out
    from drake_walk.common.errors import InputError
    with pytest.raises(InputError, match="gait.step_period is not on a line of its own"):
        check_writable((HUMANOID.parent / "g1" / "robot.yaml").read_text(), "g1.yaml")


@pytest.mark.slow
def test_tune_writes_the_best_of_its_walks(tmp_path, capsys):
    out = tmp_path / "drafted.yaml"
    assert main(["robots", "new", str(HUMANOID / "humanoid.urdf"), "--out", str(out)]) == 0
    before = out.read_text()
    assert main(["robots", "tune", str(out), "--steps", "2", "--budget", "3"]) == 0
    log = capsys.readouterr().out
    walks = [line for line in log.splitlines() if line.startswith("  T ")]
    assert len(walks) == 3 and "robots tune: wrote" in log
    load_robot_description(str(out))  # still a description
    text = out.read_text()
    assert "best of 3 2-step walks" in log
    assert (text == before) == ("# tuned (was" not in text)
