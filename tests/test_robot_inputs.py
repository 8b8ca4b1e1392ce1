"""Robot descriptions and models get a clean answer for every hostile input.

Each broken description or model below goes through the command line (`drake-walk plan`
or `dance`, refused before any simulation): exit 2, one stderr line naming the field or
the model's element, no output folder. The property tests mutate the bundled
descriptions (models/*/robot.yaml) and the humanoid's URDF one field at a time: every
mutation either loads and passes preflight or is refused naming what was mutated, and
an impossible value (NaN, infinity, text in a number, control characters in a name) is
never accepted. The same cases, in subprocesses, are in scripts/hostile_inputs.py.
"""

import copy
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from hostile import (
    FAST,
    HOSTILE,
    REPO,
    examples,
    one_line_error,
    run_main,
    subprocess_env,
)
from hypothesis import given, settings
from hypothesis import strategies as st

from drake_walk.common.errors import InputError
from drake_walk.runs.preflight import load_runnable_scenario

sys.path.insert(0, str(REPO / "scripts"))
from hostile_inputs import (  # noqa: E402  (the one table of broken robots)
    HUMANOID_MODEL,
    HUMANOID_URDF,
    broken_robots,
    replace_once as _replace,
    write_robot as _write_robot,
)

CASES = broken_robots()

def _refused(tmp_path, capfd, robot, command, *says):
    out = tmp_path / "out"
    argv = ([command, "--steps", "1", "--dt", "0.1"] if command == "plan"
            else [command, "--duration", "1", "--no-replay"])
    code, _, err = run_main(argv + ["--robot", robot, "--out", out], capfd)
    one_line_error(code, err, *says)
    assert "\x1b" not in err
    assert not out.exists()


@pytest.mark.parametrize("description, model, command, says", CASES.values(),
                         ids=CASES.keys())
def test_the_issues_descriptions_and_models(tmp_path, capfd, description, model,
                                            command, says):
    _refused(tmp_path, capfd, _write_robot(tmp_path, description, model), command, says)


def test_a_model_that_is_a_folder(tmp_path, capfd):
    (tmp_path / "folder.urdf").mkdir()
    robot = _write_robot(tmp_path, _replace(HUMANOID_MODEL, str(tmp_path / "folder.urdf")),
                         None)
    _refused(tmp_path, capfd, robot, "plan", "is a folder, not a model file")


def test_an_unreadable_file_url(tmp_path, capfd):
    if os.getuid() != 0:
        model = tmp_path / "m.urdf"
        model.write_text(HUMANOID_URDF)
        model.chmod(0)
        robot = _write_robot(tmp_path, _replace(HUMANOID_MODEL, model.as_uri()), None)
        _refused(tmp_path, capfd, robot, "plan", "cannot read it")
        return
    # root reads every file: the run is an ordinary user's ('nobody').
    if shutil.which("setpriv") is None:
        pytest.skip("needs setpriv to run as 'nobody'")
    home = Path(tempfile.mkdtemp(prefix="drake-walk-nobody-"))
    try:
        os.chmod(home, 0o755)
        model = home / "m.urdf"
        model.write_text(HUMANOID_URDF)
        model.chmod(0o600)  # root's
        robot = _write_robot(home, _replace(HUMANOID_MODEL, model.as_uri()), None)
        robot.chmod(0o644)
        work = home / "work"  # where 'nobody' may write (its output, matplotlib's cache)
        work.mkdir()
        os.chown(work, 65534, 65534)
        result = subprocess.run(
            ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups",
             sys.executable, "-m", "drake_walk.cli", "plan", "--robot", str(robot),
             "--out", str(work / "out")], capture_output=True, text=True, timeout=120,
            env={**subprocess_env(), "MPLCONFIGDIR": str(work)}, cwd=work)
        if "No module named" in result.stderr or "Permission denied: '/" in result.stderr:
            pytest.skip("'nobody' cannot run the package from here")
        one_line_error(result.returncode, result.stderr, "cannot read it")
        assert not (work / "out").exists()
    finally:
        shutil.rmtree(home)


# ----- property: every field of every bundled description, and the URDF's elements ------


def _leaves(data, path=()):
    """(path, value) of every scalar inside the YAML data of a description."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _leaves(value, path + (key,))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from _leaves(value, path + (i,))
    else:
        yield path, data


BUNDLED = {path.parent.name: yaml.safe_load(path.read_text())
           for path in sorted((REPO / "models").glob("*/robot.yaml"))}
LEAVES = [(robot, path) for robot, data in BUNDLED.items()
          for path, _ in _leaves(data) if path[0] not in ("model", "packages")]
NAME_HOSTILE = ["a\nb", "\x1b[2J", "x" * 300, "\t"]


def _set(data, path, value):
    data = copy.deepcopy(data)
    target = data
    for part in path[:-1]:
        target = target[part]
    target[path[-1]] = value
    return data


def _label(path):
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path)[1:]


class _Hang(Exception):
    pass


def _within(seconds):
    """Raises _Hang in the test if the block runs over `seconds` (a hang is a failure
    of its own, not a test run that never ends)."""
    def on_alarm(signum, frame):
        raise _Hang(f"over {seconds} s")
    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)

    class Guard:
        def __enter__(self):
            return self

        def __exit__(self, *exc):
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
            return False
    return Guard()


def _load_or_refuse(robot_file: Path, command: str):
    """None if the robot loads and passes preflight for `command`, else the one-line
    refusal. Anything else (a traceback, a hang) fails the test."""
    try:
        with _within(120):
            load_runnable_scenario(command, None, str(robot_file),
                                   steps=1 if command == "plan" else None,
                                   duration=1.0 if command == "dance" else None)
    except InputError as e:
        assert "\n" not in str(e) and "\x1b" not in str(e), repr(str(e))
        return str(e)
    return None


def _impossible(original, value) -> bool:
    """Whether `value` cannot be right where the bundled description has `original`:
    not a finite number where a number was, or control characters in a name."""
    if isinstance(original, (int, float)) and not isinstance(original, bool):
        return not (isinstance(value, (int, float)) and not isinstance(value, bool)
                    and math.isfinite(value))
    if isinstance(original, str):
        return isinstance(value, str) and (not value.isprintable() or len(value) > 200)
    return False


@settings(FAST, max_examples=examples(20))
@given(leaf=st.sampled_from(LEAVES),
       value=st.sampled_from(HOSTILE) | st.sampled_from(NAME_HOSTILE))
def test_a_mutated_description_loads_or_names_the_field(tmp_path, leaf, value):
    robot, path = leaf
    data = BUNDLED[robot]
    parsed = yaml.safe_load(f"v: {value}")["v"] if value not in NAME_HOSTILE else value
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    robot_file = folder / "robot.yaml"
    robot_file.write_text(yaml.safe_dump(_set(data, path, parsed)))
    command = "dance" if path[0] == "dance" else "plan"
    message = _load_or_refuse(robot_file, command)
    original = _leaves_value(data, path)
    if message is None:
        assert not _impossible(original, parsed), (
            f"{robot}: {_label(path)} = {parsed!r} accepted")
        return
    label = _label(path)
    # The field as written (a dict key or list item by its parent's name).
    names = {label, label.split(".")[-1], re.sub(r"\[\d+\]$", "", label).split(".")[-1]}
    assert any(name in message for name in names) or _related(path, message), (
        f"{robot}: {label} = {parsed!r}: {message}")


def _leaves_value(data, path):
    for part in path:
        data = data[part]
    return data


# A field refused through what it makes impossible, by that quantity's name.
_RELATED_FIELDS = {
    "gait": ("gait.", "nominal posture", "cannot stand", "--steps", "walk.", "controller."),
    "legs": ("legs[", "sole", "frame", "exactly two"),
    "arms": ("arms[", "arm_joint_labels", "dance", "limb names"),
    "arm_joint_labels": ("arm_joint_labels", "dance"),
    "nominal_com_height": ("nominal_com_height", "body_center_height_above_com"),
    "body_center": ("body_center", "floating base"),
    "name": ("name", "limb names"),
    "held_joints": ("held_joints", "cannot stand"),
    "initial_guess": ("initial_guess", "cannot stand"),
    "body_center_height_above_com": ("body_center_height_above_com", "cannot stand"),
    "dance": ("dance",),
    "servos": ("servos",),
}


def _related(path, message):
    return any(text in message for text in _RELATED_FIELDS.get(path[0], ()))


# The humanoid's URDF, element by element: each attribute a hostile value.
_URDF_ROOT = ET.fromstring(HUMANOID_URDF)
URDF_ATTRIBUTES = sorted(
    {(element.tag, key) for element in _URDF_ROOT.iter()
     for key in element.attrib
     if element.tag in ("mass", "inertia", "limit", "origin", "axis", "box", "sphere",
                        "cylinder")})
URDF_HOSTILE = ["nan", "inf", "-inf", "-1", "0", "1e300", "abc", "", "1 2"]


@settings(FAST, max_examples=examples(15))
@given(attribute=st.sampled_from(URDF_ATTRIBUTES), value=st.sampled_from(URDF_HOSTILE),
       which=st.integers(min_value=0, max_value=50))
def test_a_mutated_urdf_loads_or_names_the_element(tmp_path, attribute, value, which):
    tag, key = attribute
    root = ET.fromstring(HUMANOID_URDF)
    elements = [e for e in root.iter(tag) if key in e.attrib]
    element = elements[which % len(elements)]
    element.set(key, value)
    folder = Path(tempfile.mkdtemp(dir=tmp_path))
    robot_file = _write_robot(folder, None, ET.tostring(root, encoding="unicode"))
    message = _load_or_refuse(robot_file, "plan")
    number = value not in ("abc", "", "1 2") and math.isfinite(float(value))
    if message is None:
        assert number, f"<{tag} {key}={value!r}> accepted"
        if tag == "mass" or (tag, key) in (("box", "size"), ("sphere", "radius"),
                                           ("cylinder", "radius")):
            assert float(value) >= 0, f"<{tag} {key}={value!r}> accepted"
        if tag in ("mass", "box", "sphere", "cylinder") or (tag, key) == ("origin", "xyz"):
            assert float(value) < 1e300, f"<{tag} {key}={value!r}> accepted"
        return
    assert "m.urdf" in message or "robot 'humanoid'" in message, message
