"""Every input gets a clean answer: one test group per class of hostile input.

1. the output location, checked before any work;  2. interruptions and stale staging
folders;  3. `report` on a damaged log;  4. fields checked when the scenario loads, for
every command;  5. YAML reading;  6. sizes bounded before allocating;  7. impossible runs
refused before simulating, falls and non-finite figures exit 1, strict JSON;  8.
messages that name the field as the user wrote it.

Property-based (hypothesis) where the class is open-ended: output paths, damaged logs,
every scenario field against hostile values, YAML number spellings and duplicate keys,
foot spacing, JSON. The long list of concrete inputs run against the command line in
subprocesses is scripts/hostile_inputs.py (its table: /work/notes/hostile_inputs_result.md).
"""

import dataclasses
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from hostile import FAST, HOSTILE, one_line_error, run_main, subprocess_env, write
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from drake_walk import cli
from drake_walk.analysis.report import LOG_NAME, compute_metrics, load_log
from drake_walk.analysis.strict_json import dumps, non_finite_paths
from drake_walk.analysis.verdict import run_failures
from drake_walk.runs.preflight import check_runnable, rectangles_overlap
from drake_walk.common.errors import InputError
from drake_walk.runs.output_folder import (
    MARKER_NAME,
    atomic_output_dir,
    check_output_dir,
    remove_stale_staging,
)
from drake_walk.config.scenario import MAX_STEPS, Scenario, load_scenario
from drake_walk.common.yaml_files import load_yaml_file

# The legs go limp: the robot falls within half a second (a run of a few seconds).
LIMP = "robot: {servos: {leg_kp: 0.0, leg_kd: 0.0}}\n"


# ----- 1. the output location ------------------------------------------------------------


@pytest.mark.parametrize("out, says", [
    ("/proc/x", "/proc"), ("", "--out ''"), ("/dev/null", "existing file"),
    ("m" * 256, "255"), ("/".join(["p" * 200] * 21), "too long")])
def test_bad_output_locations_are_one_line(tmp_path, capfd, monkeypatch, out, says):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_main(["plan", "--steps", "1", "--out", out], capfd)
    one_line_error(code, err, says)
    assert list(tmp_path.iterdir()) == []


def test_a_parent_that_is_a_file(tmp_path, capfd):
    (tmp_path / "file").write_text("mine")
    code, _, err = run_main(["plan", "--out", tmp_path / "file" / "sub"], capfd)
    one_line_error(code, err, "is a file")


def test_the_location_is_checked_before_simulating(tmp_path, capfd, monkeypatch):
    import drake_walk.runs.walk as walk

    def must_not_run(*args, **kwargs):
        raise AssertionError("walk simulated before its output location was checked")
    monkeypatch.setattr(walk, "run_walk", must_not_run)
    code, _, err = run_main(["walk", "--steps", "1", "--no-replay", "--out", "/proc/x"],
                            capfd)
    one_line_error(code, err, "/proc/x")


def test_a_250_character_name_is_written(tmp_path):
    out = tmp_path / ("n" * 250)  # legal; its staging name is shortened to fit
    with atomic_output_dir(out) as staging:
        assert len(staging.name) <= 255
        (staging / "a.txt").write_text("x")
    assert (out / "a.txt").read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]


def test_out_dot_writes_into_the_folder_the_user_stands_in(tmp_path, capfd,
                                                           monkeypatch):
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    inode = here.stat().st_ino
    for _ in range(2):  # the second run replaces the first run's files, in place
        code, _, err = run_main(["plan", "--steps", "1", "--dt", "0.1", "--out", "."],
                                capfd)
        assert code == 0, err
        assert here.stat().st_ino == inode and Path.cwd() == here
        assert {"plan.npz", MARKER_NAME} <= {p.name for p in here.iterdir()}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["here"]  # no staging left


def test_a_file_the_user_added_to_an_earlier_output_is_not_deleted(tmp_path, capfd):
    out = tmp_path / "out"
    assert run_main(["plan", "--steps", "1", "--dt", "0.1", "--out", out], capfd)[0] == 0
    scenario = write(out, "gait: {half_step_length: 0.12}\n")  # the user's, since
    code, _, err = run_main(["plan", "--steps", "1", "--scenario", scenario, "--out",
                             out], capfd)
    one_line_error(code, err, "s.yaml", "did not write")
    assert scenario.is_file()
    # report keeps such files (it copies the folder over), so it may run there.
    with atomic_output_dir(out, keeps_added_files=True) as staging:
        shutil.copy2(scenario, staging / scenario.name)
    assert scenario.is_file()


AS_NOBODY = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"]


def _nobody_can_run_the_package() -> str | None:
    """Why the package cannot run as 'nobody' here, or None if it can: a clone or a
    virtual environment in a folder only its owner may enter (root's home) is out of
    that user's reach, wherever the test's own folders lie."""
    probe = subprocess.run([*AS_NOBODY, sys.executable, "-c", "import drake_walk.cli"],
                           capture_output=True, text=True, timeout=120,
                           env=subprocess_env(), cwd="/")
    if probe.returncode == 0:
        return None
    return (f"'nobody' cannot import drake_walk from {sys.executable} "
            f"({probe.stderr.strip().splitlines()[-1] if probe.stderr.strip() else probe.returncode})")


@pytest.mark.skipif(os.getuid() != 0 or shutil.which("setpriv") is None,
                    reason="runs the command as 'nobody' (needs root and setpriv)")
def test_an_unwritable_parent_as_an_ordinary_user():
    reason = _nobody_can_run_the_package()
    if reason is not None:
        pytest.skip(reason)
    # pytest's own tmp_path lies in a folder only root may enter: 'nobody' needs a
    # folder of its own to stand in.
    home = Path(tempfile.mkdtemp(prefix="drake-walk-nobody-"))
    try:
        os.chmod(home, 0o755)
        locked = home / "locked"
        locked.mkdir(mode=0o555)
        os.chmod(locked, 0o555)
        cache = home / "matplotlib"  # matplotlib's cache, where 'nobody' may write
        cache.mkdir()
        os.chown(cache, 65534, 65534)
        result = subprocess.run(
            [*AS_NOBODY, sys.executable, "-m", "drake_walk.cli", "plan", "--out",
             str(locked / "out")],
            capture_output=True, text=True, timeout=120,
            env={**subprocess_env(), "MPLCONFIGDIR": str(cache)}, cwd=home)
        one_line_error(result.returncode, result.stderr, "locked")
        assert list(locked.iterdir()) == []
    finally:
        os.chmod(home / "locked", 0o755)
        shutil.rmtree(home)


path_part = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\0/"),
                    min_size=1, max_size=300)


@FAST
@given(parts=st.lists(path_part, min_size=1, max_size=3))
def test_any_output_path_is_accepted_or_refused_in_one_line(tmp_path, parts):
    out = tmp_path.joinpath(*parts)
    try:
        target = check_output_dir(out)
    except InputError as e:
        assert "\n" not in str(e) and len(str(e)) < 600
        return
    assert target.is_absolute()
    # The check wrote nothing (its probe folder is gone again).
    assert not any(p.name.startswith(".drake-walk-probe") for p in tmp_path.rglob("*"))


# ----- 2. interruptions -------------------------------------------------------------------


@pytest.mark.parametrize("interrupt, status, says", [
    (KeyboardInterrupt, 130, "interrupted"), ("SIGTERM", 143, "terminated")])
def test_interrupts_are_one_line_and_leave_no_staging(tmp_path, capfd, monkeypatch,
                                                      interrupt, status, says):
    import drake_walk.runs.plan as plan

    def interrupted(scenario, out_dir, **kwargs):
        with atomic_output_dir(out_dir) as staging:
            (staging / "half.npz").write_bytes(b"half")
            if interrupt == "SIGTERM":
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(5)
            raise interrupt()
    monkeypatch.setattr(plan, "write_plan", interrupted)
    code, _, err = run_main(["plan", "--out", tmp_path / "out"], capfd)
    one_line_error(code, err, says, status=status)
    assert list(tmp_path.iterdir()) == []
    assert signal.getsignal(signal.SIGTERM) is not cli._on_signal  # restored


def test_sigterm_to_a_running_simulation(tmp_path):
    process = subprocess.Popen(
        [sys.executable, "-m", "drake_walk.cli", "dance", "--duration", "40",
         "--no-replay", "--out", "out"], cwd=tmp_path, env=subprocess_env(),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Imports and the nominal posture take 1-3 s, then 41 simulated seconds (over 15 s
    # of wall time on this machine): the signal comes while it simulates (or, on a
    # slow machine, while it starts up, which must end the same way).
    time.sleep(4.0)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    one_line_error(process.returncode, err, "terminated", status=143)
    assert list(tmp_path.iterdir()) == []


def _staging(parent, name, marker=True):
    folder = parent / name
    folder.mkdir()
    if marker:
        (folder / MARKER_NAME).write_text("x")
    return folder


def test_stale_staging_of_dead_writers_only_is_removed(tmp_path):
    dead = 4194000  # no process has this pid here (pid_max is 4194304)
    assume_dead = subprocess.run(["kill", "-0", str(dead)], capture_output=True)
    assert assume_dead.returncode != 0
    gone = _staging(tmp_path, f".out.{dead}-abcdefgh")
    empty = _staging(tmp_path, f".out.{dead}-ijklmnop", marker=False)
    live = _staging(tmp_path, f".out.{os.getpid()}-abcdefgh")
    other_name = _staging(tmp_path, f".other.{dead}-abcdefgh")
    foreign = _staging(tmp_path, f".out.{dead}-qrstuvwx", marker=False)
    (foreign / "precious.txt").write_text("not ours")
    not_staging = _staging(tmp_path, ".out.notapid-abcdefgh")
    removed = remove_stale_staging(tmp_path / "out")
    assert sorted(removed) == sorted([gone, empty])
    assert all(p.exists() for p in (live, other_name, foreign, not_staging))


def test_a_killed_swap_puts_the_earlier_output_back(tmp_path):
    backup = _staging(tmp_path, ".out.4194000-old")
    (backup / "plan.npz").write_bytes(b"earlier")
    with atomic_output_dir(tmp_path / "out") as staging:  # the next run cleans up first
        assert (tmp_path / "out" / "plan.npz").read_bytes() == b"earlier"
        (staging / "plan.npz").write_bytes(b"new")
    assert (tmp_path / "out" / "plan.npz").read_bytes() == b"new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_staging_folder_names_its_writer(tmp_path):
    with atomic_output_dir(tmp_path / "out") as staging:
        assert staging.name.startswith(f".out.{os.getpid()}-")


# ----- 3. report on a damaged log --------------------------------------------------------


@pytest.fixture(scope="module")
def dance_run(tmp_path_factory):
    """A real dance run's folder (half a second of dancing)."""
    folder = tmp_path_factory.mktemp("dance") / "run"
    scenario = folder.parent / "s.yaml"
    scenario.write_text("dance: {start_time: 0.1}\n")
    code = cli.main(["dance", "--duration", "0.5", "--no-replay", "--scenario",
                     str(scenario), "--out", str(folder)])
    assert code == 0
    return folder


def _figures(metrics):
    return {k: v for k, v in metrics.items() if k not in ("wall_time_s",
                                                          "real_time_factor")}


def _copy_run(dance_run, tmp_path):
    folder = tmp_path / "run"
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(dance_run, folder)
    return folder


def _arrays(path):
    with np.load(path, allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


@pytest.mark.parametrize("damage", ["empty", "truncated", "random", "flipped",
                                    "missing key", "object array"])
def test_report_on_the_issues_damaged_logs(dance_run, tmp_path, capfd, damage):
    folder = _copy_run(dance_run, tmp_path)
    path = folder / LOG_NAME
    data = path.read_bytes()
    if damage == "empty":
        path.write_bytes(b"")
    elif damage == "truncated":
        path.write_bytes(data[:len(data) // 2])
    elif damage == "random":
        path.write_bytes(np.random.default_rng(0).bytes(4000))
    elif damage == "flipped":
        flipped = bytearray(data)
        flipped[len(data) // 2] ^= 0x40
        path.write_bytes(bytes(flipped))
    elif damage == "missing key":
        arrays = _arrays(path)
        del arrays["zmp_measured"]
        np.savez(path, **arrays)
    else:
        arrays = _arrays(path)
        arrays["t"] = np.array([None, {"a": 1}], dtype=object)
        np.savez(path, **arrays, allow_pickle=True)
    before = sorted(p.name for p in folder.iterdir())
    code, _, err = run_main(["report", folder], capfd)
    one_line_error(code, err, str(path))
    assert sorted(p.name for p in folder.iterdir()) == before


@FAST
@given(data=st.data())
def test_any_damage_is_refused_or_changes_nothing(dance_run, tmp_path, data):
    """Property: a damaged log either fails in one InputError naming log.npz, or (a byte
    the reader does not use) gives exactly the undamaged log's figures."""
    folder = _copy_run(dance_run, tmp_path)
    path = folder / LOG_NAME
    original = _figures(compute_metrics(load_log(dance_run)))
    kind = data.draw(st.sampled_from(["truncate", "flip", "bytes", "drop", "retype",
                                      "reshape"]), label="damage")
    raw = path.read_bytes()
    if kind == "truncate":
        path.write_bytes(raw[:data.draw(st.integers(0, len(raw) - 1))])
    elif kind == "flip":
        damaged = bytearray(raw)
        damaged[data.draw(st.integers(0, len(raw) - 1))] ^= data.draw(st.integers(1, 255))
        path.write_bytes(bytes(damaged))
    elif kind == "bytes":
        path.write_bytes(data.draw(st.binary(min_size=0, max_size=2000)))
    else:
        arrays = _arrays(path)
        key = data.draw(st.sampled_from(sorted(arrays)), label="key")
        if kind == "drop":
            del arrays[key]
        elif kind == "retype":
            arrays[key] = data.draw(st.sampled_from([
                np.array("text"), np.array([1j, 2j]), np.array(["a", "b"]),
                np.zeros((0,)), np.array(np.nan)]))
        else:
            value = arrays[key]
            arrays[key] = value.reshape(-1)[:max(1, value.size // 2)] if value.size else \
                np.zeros(3)
        np.savez(path, **arrays)
    try:
        log = load_log(folder)
        metrics = compute_metrics(log)
    except InputError as e:
        assert "\n" not in str(e) and LOG_NAME in str(e)
        return
    except Exception as e:  # report_folder's own net: still one line, exit 2
        from drake_walk.analysis.report import COMPUTE_ERRORS
        assert isinstance(e, COMPUTE_ERRORS), repr(e)
        return
    if kind in ("truncate", "flip", "bytes"):
        assert _figures(metrics) == original


# ----- 4. fields checked when the scenario loads, for every command ---------------------


@pytest.mark.parametrize("text, says", [
    ("random_seed: 3\n", "random_seed"),  # removed: nothing used it
    ("robot: {model_url: x.urdf}\n", "robot.model_url"),  # replaced by robot.description
    ("plant: {discrete_contact_approximation: foo}\n",
     "plant.discrete_contact_approximation"),
    ("simulator: {integration_scheme: bogus}\n", "simulator.integration_scheme"),
    ("simulator: {start_time: 3.0}\n", "simulator.start_time"),
    ("controller: {k_p: [7.0, 1.8]}\n", "controller.k_p[0]"),
    ("resolver: {foot_position: 1000.0}\n", "resolver.foot_position"),
    ("log_period: 100.0\n", "log_period")])
def test_fields_refused_at_load(tmp_path, text, says):
    with pytest.raises(InputError, match=None) as error:
        load_scenario(write(tmp_path, text))
    assert says in str(error.value)


@pytest.mark.parametrize("command", ["plan", "walk", "dance", "diagrams"])
def test_the_nominal_posture_is_checked_for_every_command(command):
    scenario = Scenario()
    scenario.gait.com_height = 2.0
    scenario.validate()  # each field on its own is fine
    with pytest.raises(InputError, match="gait.com_height = 2.0"):
        check_runnable(scenario, command)


def test_plan_refuses_the_gains_walk_refuses(tmp_path, capfd):
    path = write(tmp_path, "controller: {k_c: [6.6, 1.0]}\n")
    code, _, err = run_main(["plan", "--scenario", path, "--out", tmp_path / "o"], capfd)
    one_line_error(code, err, "controller.k_p[1]", "unstable")


# ----- 8 (and 4). every field, against hostile values ------------------------------------


def _leaf_fields(schema, prefix=""):
    """(dotted path, type) of every scalar field of a scenario section, recursively."""
    if dataclasses.is_dataclass(schema):
        fields = [(f.name, f.type) for f in dataclasses.fields(schema)]
    else:
        fields = [(f.name, f.type) for f in schema.__fields__]
    for name, kind in fields:
        path = f"{prefix}.{name}" if prefix else name
        if kind in (float, int, bool, str):
            yield path, kind
        elif isinstance(kind, type) and (dataclasses.is_dataclass(kind)
                                         or hasattr(kind, "__fields__")):
            yield from _leaf_fields(kind, path)
        elif getattr(kind, "__origin__", None) is list and kind.__args__[0] is float:
            yield path, list


SCALAR_FIELDS = sorted(_leaf_fields(Scenario))


def _nested(path, value):
    parts = path.split(".")
    text = value
    for part in reversed(parts):
        text = f"{{{part}: {text}}}"
    return text + "\n"


def test_every_field_is_listed():
    names = {path for path, _ in SCALAR_FIELDS}
    assert {"gait.step_period", "walk.push.force", "plant.time_step",
            "simulator.integration_scheme", "controller.k_p", "walk.steps"} <= names
    assert len(names) >= 40


@settings(FAST, max_examples=150)
@given(field=st.sampled_from(SCALAR_FIELDS), value=st.sampled_from(HOSTILE),
       command=st.sampled_from(["plan", "walk", "dance"]))
def test_a_hostile_value_is_accepted_or_named(tmp_path, field, value, command):
    """Property: any field given any hostile value either loads and passes every check
    a run needs, or is refused in one line that names the field as written."""
    path, _ = field
    scenario_file = write(tmp_path, _nested(path, value))
    try:
        scenario = load_scenario(scenario_file)
        check_runnable(scenario, command, steps=1 if command != "dance" else None,
                       duration=0.5 if command == "dance" else None)
    except InputError as e:
        message = str(e)
        assert "\n" not in message
        named = path.split(".")[-1] in message or path in message
        # A value refused for what it does to another field names both (or the one it
        # makes impossible, e.g. a huge com_height for the nominal posture).
        assert named or _names_a_related_field(path, message), message
        assert "Side." not in message and "plan.steps" not in message  # internal names
        return
    # Accepted: the value is one a run can use.
    assert scenario is not None


_RELATED = {
    # A field refused through the check of the quantity it feeds, by that quantity's
    # name: the posture, the run's length, the swing, the loop stability.
    "gait.half_step_width": ("gait.com_height",),
    "gait.half_step_length": ("gait.step_period",),
    "walk.step_height": ("gait.step_period",),
    "dance.ramp_time": ("dance.waves", "--duration", "dance.duration"),
    "dance.start_time": ("dance.waves",),
    "dance.duration": ("dance.ramp_time", "--duration"),
    "walk.steps": ("--steps",),
    "gait.com_height": ("controller.k_p",),
    "controller.k_c": ("controller.k_p",),
    "control_period": ("resolver.", "controller.k_c", "dance.com_gain"),
    "plant.time_step": ("control_period",),
    "walk.initial_standing_time": ("walk.push.start_time",),
    "walk.final_standing_time": ("walk.push.start_time",),
    "gait.step_period": ("walk.push.start_time", "gait.double_support_change_time"),
    "gait.double_support_change_time": ("gait.step_period",),
    "walk.push.duration": ("walk.push",),
    "walk.push.force": ("walk.push.start_time",),
    "walk.push.start_time": ("walk.push",),
}


def _names_a_related_field(path, message):
    return any(other in message for other in _RELATED.get(path, ()))


# ----- 5. YAML reading --------------------------------------------------------------------


@FAST
@given(value=st.floats(min_value=1e-6, max_value=1e6, allow_nan=False),
       style=st.sampled_from(["{:e}", "{:E}", "{:.3e}", "{:g}", "{:.10g}", "{!r}"]))
def test_yaml_12_floats_are_read_as_numbers(tmp_path, value, style):
    text = style.format(value)
    assume("inf" not in text and "nan" not in text)
    scenario = load_yaml_file(write(tmp_path, f"walk: {{push: {{force: {text}}}}}\n"),
                              Scenario, "scenario")
    assert scenario.walk.push.force == pytest.approx(float(text), rel=1e-12)


@pytest.mark.parametrize("text", ["1e-3", "1e6", "1.0e6", "-2E+2", ".5e1"])
def test_the_issues_floats(tmp_path, text):
    scenario = load_yaml_file(write(tmp_path, f"walk: {{push: {{force: {text}}}}}\n"),
                              Scenario, "scenario")
    assert scenario.walk.push.force == float(text)


@FAST
@given(field=st.sampled_from(SCALAR_FIELDS), flow=st.booleans())
def test_a_key_given_twice_is_refused(tmp_path, field, flow):
    path, _ = field
    section, _, key = path.rpartition(".")
    body = f"{{{key}: 1, {key}: 2}}" if flow else f"\n  {key}: 1\n  {key}: 2"
    text = f"{section.split('.')[0]}: {body}\n" if section.count(".") == 0 and section \
        else f"{key}: 1\n{key}: 2\n"
    assume(section.count(".") == 0)
    with pytest.raises(InputError, match="given twice") as error:
        load_yaml_file(write(tmp_path, text), Scenario, "scenario")
    assert key in str(error.value)


@FAST
@given(junk=st.binary(min_size=1, max_size=8).filter(
    lambda b: not _is_utf8(b"gait: {}\n# " + b)))
def test_bytes_that_are_not_utf8(tmp_path, junk):
    path = tmp_path / "s.yaml"
    data = b"gait: {}\n# " + junk + b"\n"
    path.write_bytes(data)
    with pytest.raises(InputError, match="not UTF-8") as error:
        load_scenario(path)
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[:e.start].count(b"\n") + 1
    assert f"line {line}" in str(error.value) and str(path) in str(error.value)


def _is_utf8(data):
    try:
        data.decode("utf-8")
        return True
    except UnicodeDecodeError:
        return False


@pytest.mark.parametrize("text", ["", "# only a comment\n", "\n\n# a\n  # b\n", "---\n"])
def test_comment_only_is_empty(tmp_path, text):
    from pydrake.common.yaml import yaml_dump_typed  # (Drake's config structs compare
    # by identity: compare the scenarios as text)
    assert yaml_dump_typed(load_scenario(write(tmp_path, text))) == yaml_dump_typed(
        load_scenario(None))


# ----- 6. sizes --------------------------------------------------------------------------


@pytest.mark.parametrize("argv, says", [
    (["plan", "--steps", "99999999999999999999"], f"[0, {MAX_STEPS}]"),
    (["plan", "--periodic", "--steps", "0"], "at least 1 period"),
    (["dance", "--duration", "1e9", "--no-replay"], "at most 1200 s"),
    (["plan", "--dt", "1e-300"], "dt")])
def test_counts_are_bounded_before_allocating(tmp_path, capfd, argv, says):
    code, _, err = run_main(argv + ["--out", tmp_path / "o"], capfd)
    one_line_error(code, err, says)


@pytest.mark.parametrize("text, says", [
    ("walk: {steps: 99999999999999999999}\n", "walk.steps"),
    ("walk: {initial_standing_time: 1.0e9}\n", "at most 1200 s"),
    ("log_period: 1.0e-9\n", "log_period")])
def test_scenario_sizes_say_the_limit(tmp_path, text, says):
    with pytest.raises(InputError) as error:
        check_runnable(load_scenario(write(tmp_path, text)), "walk", steps=None)
    assert says in str(error.value)


# ----- 7. impossible runs -----------------------------------------------------------------


@FAST
@given(half_width=st.floats(min_value=0.0, max_value=0.2))
def test_feet_that_would_overlap_are_refused(half_width):
    scenario = Scenario()
    scenario.gait.half_step_width = half_width
    # The default soles are 0.12 m wide and keep 0.01 m apart: A >= 0.065 m.
    try:
        check_runnable(scenario, "plan", steps=2)
    except InputError as e:
        assert half_width < 0.065 + 1e-9 or "gait.com_height" in str(e), str(e)
        assert "gait.half_step_width" in str(e)
        return
    assert half_width >= 0.065 - 1e-9


def test_rectangles_overlap():
    square = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
    assert rectangles_overlap(square, square + 1.5)
    assert not rectangles_overlap(square, square + [2.5, 0])
    diamond = np.array([[1.5, 0], [0, 1.5], [-1.5, 0], [0, -1.5]]) + [2.6, 2.6]
    assert not rectangles_overlap(square, diamond)  # apart along a diagonal only


@pytest.mark.parametrize("text, says", [
    ("gait: {step_period: 0.05, double_support_change_time: 0.01}\n", "rad/s"),
    ("walk:\n  footsteps:\n    - {side: left, x: 0.0, y: -0.09}\n", "walk.footsteps[0]"),
    ("walk: {sideways_step: -0.2}\n", "walk.sideways_step"),
    ("dance:\n  waves:\n    - {joint: elbow, amplitude: 10.0, period: 0.1}\n", "limits"),
    ("dance:\n  waves:\n    - {joint: elbow, offset: -0.8, amplitude: 0.7, "
     "period: 0.1}\n", "rad/s"),
    ("dance:\n  waves:\n    - {joint: shoulder_roll, offset: 3.0}\n", "limits")])
def test_what_cannot_be_planned_is_refused_before_simulating(tmp_path, text, says):
    command = "dance" if text.startswith("dance") else "walk"
    with pytest.raises(InputError) as error:
        check_runnable(load_scenario(write(tmp_path, text)), command)
    assert says in str(error.value)


def test_the_default_runs_pass_the_checks():
    for command in ("plan", "walk", "dance", "diagrams"):
        check_runnable(Scenario(), command)
    check_runnable(Scenario(), "plan", steps=3, periodic=True)


@pytest.mark.parametrize("command", [
    ["walk", "--steps", "0"], ["dance", "--duration", "1"],
    ["dance", "--duration", "1", "--no-compensation"]])
def test_a_fall_exits_1_in_every_simulated_command(tmp_path, capfd, command):
    path = write(tmp_path, LIMP + "walk: {initial_standing_time: 0.3, "
                                  "final_standing_time: 0.1}\n")
    out = tmp_path / "out"
    code, stdout, err = run_main(command + ["--no-replay", "--scenario", path,
                                            "--out", out], capfd)
    one_line_error(code, err, "fell", status=1)
    metrics = json.loads((out / "metrics.json").read_text(),
                         parse_constant=lambda name: pytest.fail(f"bare {name}"))
    assert metrics["fell"] is True
    assert "FELL" in stdout


@FAST
@given(value=st.recursive(
    st.floats() | st.integers() | st.booleans() | st.none() | st.text(max_size=5),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.text(max_size=4), children, max_size=4), max_leaves=20))
def test_metrics_json_is_always_strict(value):
    text = dumps({"figures": value})
    parsed = json.loads(text, parse_constant=lambda name: pytest.fail(f"bare {name}"))
    assert (len(non_finite_paths({"figures": value})) > 0) == (
        _has_non_finite(value))
    assert parsed is not None


def _has_non_finite(value):
    if isinstance(value, dict):
        return any(_has_non_finite(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_non_finite(v) for v in value)
    return isinstance(value, float) and not math.isfinite(value)


def test_run_failures():
    ok = {"kind": "walk", "fell": False, "steps_planned": 2, "steps_completed": 2,
          "zmp_inside_support_fraction": 1.0, "non_finite_figures": []}
    assert run_failures(ok) == []
    assert "fell" in run_failures({**ok, "fell": True})[0]
    assert "1 of 2 steps" in run_failures({**ok, "steps_completed": 1})[0]
    assert "17 %" in run_failures({**ok, "zmp_inside_support_fraction": 0.17})[0]
    assert "zmp_rms_error_m[0]" in run_failures(
        {**ok, "non_finite_figures": ["zmp_rms_error_m[0]"]})[0]
    assert run_failures({"kind": "dance", "fell": True, "non_finite_figures": []})


# ----- 8. messages that name the field as the user wrote it ------------------------------


@pytest.mark.parametrize("argv, says", [
    (["dance", "--duration", "inf"], "'inf': must be a finite number"),
    (["plan", "--out", ""], "--out ''")])
def test_command_line_messages(tmp_path, capfd, argv, says):
    argv = argv if "--out" in argv else argv + ["--out", tmp_path / "o"]
    code, _, err = run_main(argv, capfd)
    one_line_error(code, err, says)


@pytest.mark.parametrize("text, says", [
    ("walk: {sideways_step: 0.6}\n", "walk.sideways_step = 0.6"),
    ("walk: {yaw_per_step: 1.0}\n", "walk.yaw_per_step = 1.0"),
    ("walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09}\n"
     "    - {side: left, x: 0.3, y: 0.09}\n", "walk.footsteps[1].side = 'left'")])
def test_scenario_messages_name_the_field(tmp_path, text, says):
    with pytest.raises(InputError) as error:
        load_scenario(write(tmp_path, text))
    assert says in str(error.value)
    assert "LEFT" not in str(error.value) and "step_width" not in str(error.value)
