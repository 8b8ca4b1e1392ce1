"""Run a list of hostile and odd inputs against the `drake-walk` command line.

    python scripts/hostile_inputs.py [--out DIR] [--quick] [--only SUBSTRING]

Each input runs in a subprocess of its own, in a fresh folder, as a user would type
it; the table (input, expected and actual exit status, the last line of stderr or
'TRACEBACK', seconds) goes to stdout and to DIR/hostile_inputs.md. An input is clean
when the exit status is the expected one (2: refused; 1: the run failed, e.g. a fall;
0: odd but valid; 130/143: interrupted), stderr holds no traceback and at most one line
(Drake's own log lines, 'INFO:drake:' and 'WARNING:drake:', aside),
and its extra check (nothing written, the folder still there, ...) holds. Otherwise it
counts as a traceback, a hang (over its time limit), a silent success (exit 0 where
a refusal or a failure was due) or wrong (any other mismatch).
"""

import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PYTHON = sys.executable
NOBODY = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"]


@dataclass
class Case:
    """One input: the command's arguments (after `drake-walk`) and what must happen."""

    name: str
    group: int  # the class of input (1-8: scenarios and the command line, 9: robots)
    argv: list
    expect: int = 2
    # Text the stderr line must hold (the field as the user wrote it), if any.
    says: str = ""
    scenario: str | None = None  # YAML text written to s.yaml (argv names it 's.yaml')
    setup: object = None  # f(folder) before the run
    check: object = None  # f(folder) -> '' or what went wrong, after the run
    timeout: float = 60.0
    signal_after: float | None = None  # send SIGINT/SIGTERM after this many seconds
    signal_number: int = signal.SIGINT
    as_nobody: bool = False
    # For a damaged log: exit 0 is clean too if the figures are the undamaged log's
    # (a flipped byte in a zip field the reader does not use changes nothing).
    or_same_figures: str | None = None
    quick: bool = False  # in the --quick subset
    cwd: str = ""  # run in this subfolder of the case's folder


def plan(*extra, scenario=None, **kw):
    argv = ["plan", "--steps", "2", "--dt", "0.05"]
    if scenario is not None:
        argv += ["--scenario", "s.yaml"]
    return dict(argv=argv + list(extra) + ["--out", "out"], scenario=scenario, **kw)


def snapshot(folder: Path) -> dict:
    """Every path under `folder` (hidden ones too) with each file's size and mtime."""
    tree = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            path = Path(root) / name
            try:
                stat = path.lstat()
            except OSError:
                continue
            tree[str(path.relative_to(folder))] = (stat.st_size, stat.st_mtime_ns
                                                   if path.is_file() else None)
    return tree


def files_in_cwd(folder: Path) -> str:
    names = {p.name for p in folder.iterdir()}
    return "" if "plan.npz" in names else f"plan.npz not written into '.': {names}"


def no_staging_left(folder: Path) -> str:
    hidden = [p.name for p in folder.iterdir() if p.name.startswith(".")]
    return f"staging left: {hidden}" if hidden else ""


def stale_staging(folder: Path) -> None:
    # A killed run's staging folder (pid 4194000 runs nothing here) and one of a
    # live process (this machine's pid 1), and another output's.
    for name in (".out.4194000-abcdefgh", ".out.1-abcdefgh", ".other.4194000-abcdefgh"):
        (folder / name).mkdir()
        (folder / name / ".drake-walk-output").write_text("x")


def stale_cleaned(folder: Path) -> str:
    names = sorted(p.name for p in folder.iterdir() if p.name.startswith("."))
    want = [".other.4194000-abcdefgh", ".out.1-abcdefgh"]
    return "" if names == want else f"hidden folders after the run: {names}"


def read_only_run(folder: Path) -> None:
    import shutil
    (folder / "ro").mkdir()
    if not BASE:
        make_bases(folder.parent)
    shutil.copytree(BASE["dance"], folder / "ro" / "out")
    os.chmod(folder / "ro" / "out", 0o555)
    os.chmod(folder / "ro", 0o555)


def user_file_in_output(folder: Path) -> None:
    """out/ is an earlier plan's output, and the user has put s.yaml in it since."""
    subprocess.run([PYTHON, "-m", "drake_walk.cli", "plan", "--steps", "1", "--out",
                    str(folder / "out")], env=_env(), check=True, capture_output=True)
    (folder / "out" / "s.yaml").write_text("gait: {}\n")


def plan_folder(folder: Path) -> None:
    subprocess.run([PYTHON, "-m", "drake_walk.cli", "plan", "--steps", "1", "--out",
                    str(folder / "out")], env=_env(), check=True, capture_output=True)


def earlier_log(kind: str):
    """setup: copy the base run folder of `kind` to out/ (a run's folder)."""
    def setup(folder: Path):
        import shutil
        if not BASE:
            make_bases(folder.parent)
        shutil.copytree(BASE[kind], folder / "out")
    return setup


def damaged_log(kind: str, damage):
    def setup(folder: Path):
        earlier_log(kind)(folder)
        path = folder / "out" / "log.npz"
        damage(path)
    return setup


def _truncate(fraction):
    def damage(path):
        data = path.read_bytes()
        path.write_bytes(data[:int(len(data) * fraction)])
    return damage


def _flip(where):
    def damage(path):
        data = bytearray(path.read_bytes())
        i = int(where * (len(data) - 1)) if isinstance(where, float) else where
        data[i] ^= 0xFF
        path.write_bytes(bytes(data))
    return damage


def _rewrite(change):
    """Rewrite log.npz with `change(dict of arrays)` applied (a log that reads but
    does not fit)."""
    def damage(path):
        import numpy as np
        with np.load(path, allow_pickle=False) as data:
            log = {key: data[key] for key in data.files}
        change(log)
        path.unlink()
        np.savez(path, **log)
    return damage


def _object_array(path):
    import numpy as np
    with np.load(path, allow_pickle=False) as data:
        log = {key: data[key] for key in data.files}
    log["q"] = np.array([{"a": 1}, None], dtype=object)
    with zipfile.ZipFile(path, "w") as archive:
        for key, value in log.items():
            with archive.open(f"{key}.npy", "w") as f:
                np.lib.format.write_array(f, np.asanyarray(value), allow_pickle=True)


def _npy(path):
    import numpy as np
    with open(path, "wb") as f:  # np.save would add .npy to the name
        np.save(f, [1.0, 2.0])


def _set(key, value):
    def change(log):
        import numpy as np
        log[key] = np.asarray(value) if not callable(value) else value(log)
    return change


def _drop(key):
    def change(log):
        del log[key]
    return change


BASE = {}  # kind -> a folder written by a real run (made by make_bases)


def same_figures(kind: str):
    """check: out/metrics.json holds the base run's figures (a flip the data does not
    depend on changes nothing)."""
    def check(folder: Path) -> str:
        import json
        skip = ("wall_time_s", "real_time_factor")
        new = json.loads((folder / "out" / "metrics.json").read_text())
        old = json.loads((BASE[kind] / "metrics.json").read_text())
        same = all(new.get(k) == v for k, v in old.items() if k not in skip)
        return "" if same else "figures differ from the undamaged log's"
    return check


def make_bases(root: Path) -> None:
    env = _env()
    for kind, argv in (("dance", ["dance", "--duration", "0.5", "--no-replay"]),
                       ("walk", ["walk", "--steps", "0", "--no-replay"])):
        folder = root / f"base_{kind}"
        scenario = root / "base.yaml"
        scenario.write_text("walk: {initial_standing_time: 0.1, final_standing_time: "
                            "0.1}\ndance: {start_time: 0.1}\n")
        subprocess.run([PYTHON, "-m", "drake_walk.cli", *argv, "--scenario",
                        str(scenario), "--out", str(folder)], check=True, env=env,
                       capture_output=True, timeout=600)
        BASE[kind] = folder


def _env():
    # A matplotlib cache anyone may write (runs as nobody have no home of their own).
    cache = Path(tempfile.gettempdir()) / "hostile-inputs-mplconfig"
    cache.mkdir(exist_ok=True)
    os.chmod(cache, 0o777)
    return {**os.environ, "PYTHONPATH": str(REPO), "MPLBACKEND": "Agg",
            "MPLCONFIGDIR": str(cache)}


LONG = "n" * 250
FALLING = "robot: {servos: {leg_kp: 0.0, leg_kd: 0.0}}\n"  # the legs go limp


HUMANOID_YAML = (REPO / "models" / "humanoid" / "robot.yaml").read_text()
HUMANOID_URDF = (REPO / "models" / "humanoid" / "humanoid.urdf").read_text()
HUMANOID_MODEL = "package://drake_walk_models/humanoid/humanoid.urdf"


def replace_once(old, new, text=HUMANOID_YAML):
    """`text` with its first `old` replaced by `new` (which must be there)."""
    assert old in text, old
    return text.replace(old, new, 1)


def _billion_laughs():
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for previous, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{previous}"] * 9) + "]")
    return "\n".join(lines) + "\nname: humanoid\n"


def _without_arms():
    start, end = HUMANOID_YAML.index("arms:"), HUMANOID_YAML.index("held_joints:")
    return HUMANOID_YAML[:start] + "arms: []\n" + HUMANOID_YAML[end:]


def _all_masses(value):
    return re.sub(r'<mass value="[^"]*"/>', f'<mass value="{value}"/>', HUMANOID_URDF)


PELVIS_MASS = '<mass value="10.5"/>'


def broken_robots() -> dict:
    """The issue's broken robot descriptions and models: name -> (description text or
    None for the humanoid's, model text or None for the bundled URDF, the command
    that loads it, what its refusal must say)."""
    pelvis = lambda mass: replace_once(PELVIS_MASS, f'<mass value="{mass}"/>',  # noqa
                                       HUMANOID_URDF)
    return {
        "urdf that is not XML": (None, "this is not <xml", "plan",
                                 "not a well-formed URDF"),
        "nan mass": (None, pelvis("nan"), "plan",
                     "link 'pelvis': <inertial><mass> value='nan'"),
        "negative mass": (None, pelvis("-10.5"), "plan",
                          "link 'pelvis': <inertial><mass> value='-10.5': a mass must be in"),
        "every mass zero": (None, _all_masses("0"), "plan", "every link has zero mass"),
        "an inertia no body has": (
            None, replace_once('ixx="0.07175"', 'ixx="100"', HUMANOID_URDF), "plan",
            "link 'pelvis': <inertial><inertia>: principal moments"),
        "XML that is not a URDF": (None, "<foo/>", "plan", "not a URDF's <robot>"),
        "a joint to a link that is not there": (
            None, replace_once('<parent link="pelvis"/>', '<parent link="nowhere"/>',
                               HUMANOID_URDF), "plan",
            "Drake cannot parse it: Could not find link named 'nowhere'"),
        "<box size='nan'>": (
            None, replace_once('<box size="0.18 0.26 0.12"/>', '<box size="nan"/>',
                               HUMANOID_URDF), "plan",
            "link 'pelvis': <box size='nan'>"),
        "dance period 0": (replace_once("period: 1.6", "period: 0.0"), None, "dance",
                           "dance[2].period = 0.0"),
        "billion laughs": (_billion_laughs(), None, "plan", "aliases expand to"),
        "nominal_com_height 1000": (
            replace_once("nominal_com_height: 0.687", "nominal_com_height: 1000.0"),
            None, "plan", "nominal_com_height = 1000.0"),
        "nominal_com_height beyond the legs": (
            replace_once("nominal_com_height: 0.687", "nominal_com_height: 2.5"), None,
            "plan", "nominal_com_height = 2.5: beyond the legs' reach"),
        "body_center_height_above_com -5": (
            replace_once("body_center_height_above_com: 0.06",
                         "body_center_height_above_com: -5.0"), None, "plan",
            "body_center_height_above_com = -5.0"),
        "body_center_height_above_com nan": (
            replace_once("body_center_height_above_com: 0.06",
                         "body_center_height_above_com: .nan"), None, "plan",
            "body_center_height_above_com = nan"),
        "leg_kp 1e300": (replace_once("leg_kp: 20000.0", "leg_kp: 1.0e300"), None,
                         "plan", "servos.leg_kp = 1e+300"),
        "name with a newline and escape codes": (
            replace_once("name: humanoid", 'name: "hu\\nman\\e[31moid"'), None, "plan",
            "name = 'hu\\nman\\x1b[31moid'"),
        "arms [] with a dance": (_without_arms(), None, "dance", "arms is empty"),
        "held_joints naming a leg joint": (
            replace_once("held_joints: {}", "held_joints: {left_knee: 0.0}"), None,
            "plan", "held_joints.left_knee"),
        "nan initial_guess": (replace_once("left_knee: 0.9", "left_knee: .nan"), None,
                              "plan", "initial_guess.left_knee = nan"),
        "package URL climbing out": (
            replace_once(HUMANOID_MODEL, "package://drake_walk_models/../../../etc/x.urdf"),
            None, "plan", "leaves its package's folder"),
    }


def write_robot(folder: Path, description: str | None, model: str | None) -> Path:
    """A description file in `folder` (the humanoid's if None) whose model is `model`'s
    text written beside it (the bundled humanoid.urdf if None)."""
    text = HUMANOID_YAML if description is None else description
    if model is not None:
        (folder / "m.urdf").write_text(model)
        text = replace_once(HUMANOID_MODEL, "m.urdf", text)
    path = folder / "robot.yaml"
    path.write_text(text)
    return path


def cases() -> list[Case]:
    c = []

    def add(name, group, **kw):
        c.append(Case(name=name, group=group, **kw))

    # 1. The output location, checked before any work.
    add("--out /proc/x", 1, **plan(), says="/proc")
    c[-1].argv[-1] = "/proc/x"
    add("walk --out /proc/x (before simulating)", 1, timeout=25, says="/proc",
        argv=["walk", "--steps", "1", "--no-replay", "--out", "/proc/x"])
    add("dance --out /sys/x", 1, says="/sys",
        argv=["dance", "--duration", "0.2", "--no-replay", "--out", "/sys/x"])
    add("--out existing_file/sub", 1, says="file", setup=lambda d: (d / "file").write_text("x"),
        argv=["plan", "--out", "file/sub"], quick=True)
    add("--out existing_file", 1, says="existing file",
        setup=lambda d: (d / "file").write_text("x"), argv=["plan", "--out", "file"])
    add("--out a 250-character name", 1, expect=0, argv=["plan", "--steps", "1",
                                                         "--out", LONG],
        check=lambda d: "" if (d / LONG / "plan.npz").is_file() else "not written")
    add("--out a 256-character name", 1, says="255", argv=["plan", "--out", "m" * 256])
    add("--out a 256-character folder on the way", 1, says="255",
        argv=["plan", "--out", "m" * 256 + "/x"])
    add("--out a path of 4200 characters", 1, says="too long",
        argv=["plan", "--out", "/".join(["p" * 200] * 21)])
    add("--out ''", 1, says="--out ''", argv=["plan", "--out", ""], quick=True)
    add("--out . in an empty folder", 1, expect=0, argv=["plan", "--steps", "1",
                                                         "--out", "."],
        check=files_in_cwd)
    add("--out . in a foreign folder", 1, says="not written by drake-walk",
        setup=lambda d: (d / "mine").write_text("x"), argv=["plan", "--out", "."])
    add("--out .. (holds the current folder)", 1, says="..", argv=["plan", "--out", ".."])
    add("--out /dev/null", 1, says="/dev/null", argv=["plan", "--out", "/dev/null"])
    add("--out /dev/full/x", 1, says="/dev/full", argv=["plan", "--out", "/dev/full/x"])
    add("--out a symlink loop", 1, says="loop",
        setup=lambda d: os.symlink("loop", d / "loop"), argv=["plan", "--out", "loop/x"])
    add("--out in an unwritable parent (as nobody)", 1, as_nobody=True, says="ro",
        setup=lambda d: ((d / "ro").mkdir(), os.chmod(d / "ro", 0o555)),
        argv=["plan", "--out", "ro/out"])
    add("walk --out in an unwritable parent (as nobody, before simulating)", 1,
        as_nobody=True, says="ro", timeout=25,
        setup=lambda d: ((d / "ro").mkdir(), os.chmod(d / "ro", 0o555)),
        argv=["walk", "--steps", "1", "--no-replay", "--out", "ro/out"])
    add("--out / (root folder)", 1, says="'/'", argv=["plan", "--out", "/"])
    add("report on a run folder in a read-only folder (as nobody)", 1, as_nobody=True,
        says="ro/out", setup=read_only_run, argv=["report", "ro/out"])

    # 2. Interruptions.
    # (--steps 6: some 25 s of simulation, well past the signal)
    add("walk, Ctrl-C after 5 s (simulating)", 2, expect=130, signal_after=5.0,
        says="interrupted", argv=["walk", "--steps", "6", "--no-replay", "--out", "out"],
        check=no_staging_left, timeout=60)
    add("walk, SIGTERM after 5 s (simulating)", 2, expect=143, signal_after=5.0,
        signal_number=signal.SIGTERM, says="terminated",
        argv=["walk", "--steps", "6", "--no-replay", "--out", "out"], check=no_staging_left,
        timeout=60)
    add("dance with replay, Ctrl-C after 5 s", 2, expect=130, signal_after=5.0,
        says="interrupted", argv=["dance", "--duration", "12", "--out", "out"],
        check=no_staging_left, timeout=60)
    for after in (0.4, 0.6, 0.8, 1.0, 1.2, 1.5, 2.0):  # imports, pydrake's init, planning
        add(f"plan, Ctrl-C after {after} s (start-up)", 2, expect=130,
            signal_after=after, says="interrupted", argv=["plan", "--steps", "300",
                                                          "--out", "out"],
            check=no_staging_left)
    add("stale staging folders of a killed run", 2, expect=0, setup=stale_staging,
        check=stale_cleaned, argv=["plan", "--steps", "1", "--out", "out"])

    # 3. report on a damaged log.
    for kind in ("dance", "walk"):
        for label, damage in (("0 bytes", lambda p: p.write_bytes(b"")),
                              ("truncated to half", _truncate(0.5)),
                              ("truncated to 100 bytes", _truncate(100 / 1e9)),
                              ("truncated by 1 byte", lambda p: p.write_bytes(
                                  p.read_bytes()[:-1])),
                              ("random bytes", lambda p: p.write_bytes(
                                  random.Random(3).randbytes(5000))),
                              ("a flipped byte at 1/4", _flip(0.25)),
                              ("a flipped byte in the middle", _flip(0.5)),
                              ("a flipped byte at 3/4", _flip(0.75)),
                              ("an object array", _object_array),
                              ("no 't'", _rewrite(_drop("t"))),
                              ("no 'kind'", _rewrite(_drop("kind"))),
                              ("no 'q'", _rewrite(_drop("q"))),
                              ("'q' of the wrong width", _rewrite(_set(
                                  "q", lambda log: log["q"][:, :5]))),
                              ("'t' of one sample", _rewrite(_set(
                                  "t", lambda log: log["t"][:1]))),
                              ("'t' as text", _rewrite(_set(
                                  "t", lambda log: log["t"].astype(str)))),
                              ("'kind' = 'fly'", _rewrite(_set("kind", "fly"))),
                              ("'robot_yaml' garbage", _rewrite(_set(
                                  "robot_yaml", "legs: [1, 2"))),
                              ("a .npy, not an .npz", _npy)):
            if kind == "walk" and label in ("truncated to 100 bytes", "no 'q'",
                                            "'t' as text", "a flipped byte at 1/4"):
                continue
            add(f"report: {kind} log, {label}", 3, says="log.npz",
                setup=damaged_log(kind, damage), argv=["report", "out"],
                or_same_figures=kind if "flipped" in label else None,
                quick=False)
    add("report: walk log, no 'footsteps'", 3, says="footsteps",
        setup=damaged_log("walk", _rewrite(_drop("footsteps"))), argv=["report", "out"])
    for label, where in (("the zip's first local header", 20),
                         ("the zip's central directory", -30)):
        add(f"report: dance log, a flipped byte in {label}", 3, says="log.npz",
            setup=damaged_log("dance", _flip(where)), argv=["report", "out"],
            or_same_figures="dance")
    add("report: walk log, NaN in q", 3, says="not finite",
        setup=damaged_log("walk", _rewrite(_set(
            "q", lambda log: log["q"] * float("nan")))), argv=["report", "out"])
    add("report: log.npz is a folder", 3, says="log.npz",
        setup=lambda d: ((d / "out").mkdir(), (d / "out" / "log.npz").mkdir()),
        argv=["report", "out"])
    add("report: a log.npz of someone else's arrays", 3, says="log.npz",
        setup=lambda d: ((d / "out").mkdir(), __import__("numpy").savez(
            d / "out" / "log.npz", x=[1.0])), argv=["report", "out"])

    # 4. Fields accepted but not used, or checked only when simulating.
    for text, says in (
            ("random_seed: 3\n", "random_seed"),
            ("robot: {model_url: 'file:///nowhere.urdf'}\n", "robot.model_url"),
            ("robot: {description: nowhere}\n", "robot.description"),
            ("robot: {description: 3}\n", "robot.description"),
            ("plant: {discrete_contact_approximation: foo}\n",
             "plant.discrete_contact_approximation"),
            ("plant: {contact_model: soft}\n", "plant.contact_model"),
            ("plant: {contact_surface_representation: blob}\n",
             "plant.contact_surface_representation"),
            ("plant: {penetration_allowance: -1.0}\n", "plant.penetration_allowance"),
            ("plant: {stiction_tolerance: 0.0}\n", "plant.stiction_tolerance"),
            ("plant: {time_step: 0.0}\n", "plant.time_step"),
            ("plant: {time_step: .inf}\n", "plant.time_step"),
            ("simulator: {integration_scheme: bogus}\n", "simulator.integration_scheme"),
            ("simulator: {max_step_size: -1.0}\n", "simulator.max_step_size"),
            ("simulator: {accuracy: 0.0}\n", "simulator.accuracy"),
            ("simulator: {start_time: 5.0}\n", "simulator.start_time"),
            ("simulator: {target_realtime_rate: 1.0e-6}\n",
             "simulator.target_realtime_rate"),
            ("gait: {com_height: 2.0}\n", "gait.com_height"),
            ("gait: {com_height: 0.1}\n", "gait.com_height"),
            ("controller: {k_p: [7.0, 1.8]}\n", "controller.k_p[0]"),
            ("controller: {k_p: [3.0, -1.0]}\n", "controller.k_p[1]"),
            ("controller: {k_c: [0.0, 3.8]}\n", "controller.k_c[0]"),
            ("controller: {k_p: [3.0]}\n", "controller.k_p"),
            ("controller: {zmp_filter_time_constant: -0.1}\n",
             "controller.zmp_filter_time_constant"),
            ("resolver: {foot_position: 1000.0}\n", "resolver.foot_position"),
            ("control_period: 0.5\n", "control_period"),
            ("walk: {yaw_per_step: 0.1, sideways_step: 0.05}\n", "walk.yaw_per_step"),
            ("walk:\n  sideways_step: 0.05\n  footsteps:\n    - {side: left, x: 0.1, "
             "y: 0.09}\n", "walk.footsteps"),
            ("walk: {push: {force: 50.0, start_time: 500.0}}\n", "walk.push.start_time"),
            ("robot: {servos: {leg_kp: -1.0}}\n", "robot.servos.leg_kp"),
            ("dance: {com_gain: -1.0}\n", "dance.com_gain")):
        add(f"scenario {text.strip()!r}", 4, says=says, **plan(scenario=text),
            quick=says == "gait.com_height" and "2.0" in text)
    add("walk with unstable gains", 4, says="controller.k_p[0]", scenario=(
        "controller: {k_p: [7.0, 1.8]}\n"), argv=["walk", "--steps", "1", "--no-replay",
                                                  "--scenario", "s.yaml", "--out", "out"])
    add("dance with gait.com_height 2.0", 4, says="gait.com_height", scenario=(
        "gait: {com_height: 2.0}\n"), argv=["dance", "--duration", "0.2", "--no-replay",
                                            "--scenario", "s.yaml", "--out", "out"])
    add("diagrams with plant.contact_model soft", 4, says="plant.contact_model",
        scenario="plant: {contact_model: soft}\n",
        argv=["diagrams", "--scenario", "s.yaml", "--out", "out"])

    # 5. YAML reading.
    for text, expect, says in (
            ("gait: {double_support_change_time: 1e-1}\n", 0, ""),
            ("walk: {push: {force: 1e2, start_time: 1.0}}\n", 0, ""),
            ("gait: {step_period: 1.0e0}\n", 0, ""),
            ("gait: {half_step_length: 1E-1}\n", 0, ""),
            ("gait: {com_height: .687}\n", 0, ""),
            ("walk: {push: {force: 1e6, start_time: 1.0}}\n", 0, ""),
            ("# only a comment\n", 0, ""),
            ("", 0, ""),
            ("---\n", 0, ""),
            ("gait:\n  step_period: 1.0\n  step_period: 2.0\n", 2, "gait.step_period"),
            ("gait: {com_height: 0.6, com_height: 0.7}\n", 2, "gait.com_height"),
            ("gait: {}\ngait: {}\n", 2, "gait"),
            ("walk:\n  footsteps:\n    - {side: left, side: right, x: 0.1}\n", 2,
             "walk.footsteps[0].side"),
            ("gait: {step_period: '1.0'}\n", 0, ""),
            ("gait: {step_period: fast}\n", 2, "gait.step_period"),
            ("gait: {step_period: 1,5}\n", 2, "gait.5"),
            ("gait: {step_period: true}\n", 2, "gait.step_period"),
            ("gait: {step_period: null}\n", 2, "gait.step_period"),
            ("gait: {step_period: .nan}\n", 2, "gait.step_period"),
            ("gait: {step_period: 1e400}\n", 2, "gait.step_period"),
            ("gait: {step_period: [1.0]}\n", 2, "gait.step_period"),
            ("gait: 3\n", 2, "gait"),
            ("gait:\n", 2, "gait"),
            ("- gait\n- walk\n", 2, "mapping"),
            ("42\n", 2, "mapping"),
            ("walk: {steps: 2.5}\n", 2, "walk.steps"),
            ("walk: {steps: '2'}\n", 2, "walk.steps"),
            ("walk: {steps: 1e6}\n", 2, "walk.steps"),
            ("1: 2\n", 2, "key 1"),
            ("gait: " + "[" * 5000 + "]" * 5000 + "\n", 2, "s.yaml"),
            ("a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n"
             "c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c]\n"
             "walk: {footsteps: [*d, *d, *d, *d, *d, *d, *d, *d, *d]}\n", 2, "s.yaml"),
            ("dance: {waves: []}\n", 0, ""),
            ("gait: {step_period: !!python/object:os.system echo}\n", 2, "s.yaml"),
            ("gait: &g {step_period: 1.0}\nwalk: *g\n", 2, "walk.step_period"),
            ("gait:\n\tstep_period: 1.0\n", 2, "not valid YAML"),
            ("gait: {step_period: 1.0}\n---\ngait: {step_period: 2.0}\n", 2, "s.yaml"),
            ("walk: {first_swing: 1}\n", 2, "walk.first_swing"),
            ("walk: {first_swing: LEFT}\n", 2, "walk.first_swing")):
        add(f"YAML {text.strip()!r}", 5, expect=expect, says=says,
            **plan(scenario=text), quick=text.startswith("gait: {double"))
    add("YAML with a byte that is not UTF-8", 5, says="UTF-8",
        setup=lambda d: (d / "s.yaml").write_bytes(b"gait: {step_period: 1.0}\n# \xff\n"),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"], quick=True)
    add("YAML of 2 MB", 5, says="bytes",
        setup=lambda d: (d / "s.yaml").write_text("#" * 2_000_000 + "\n"),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])
    add("YAML holding a NUL byte", 5, says="s.yaml",
        setup=lambda d: (d / "s.yaml").write_bytes(b"gait: {}\n\0\n"),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])
    add("--scenario is a folder", 5, says="not a file",
        setup=lambda d: (d / "s.yaml").mkdir(),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])
    add("--scenario /dev/zero", 5, says="/dev/zero",
        argv=["plan", "--scenario", "/dev/zero", "--out", "out"])
    add("--scenario unreadable (as nobody)", 5, as_nobody=True, says="s.yaml",
        setup=lambda d: ((d / "s.yaml").write_text("gait: {}\n"),
                         os.chmod(d / "s.yaml", 0o000)),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])

    # 6. Sizes that hang or explode.
    for text, says in (
            ("walk: {steps: 99999999999999999999}\n", "walk.steps"),
            ("walk: {steps: 1001}\n", "walk.steps"),
            ("walk: {steps: -1}\n", "walk.steps"),
            ("walk: {initial_standing_time: 1.0e9}\n", "walk.initial_standing_time"),
            ("walk: {final_standing_time: 1.0e300}\n", "walk.final_standing_time"),
            ("gait: {step_period: 1.0e9, double_support_change_time: 0.1}\n",
             "gait.step_period"),
            ("gait: {step_period: 1.0e308, double_support_change_time: 1.0e307}\n",
             "gait.step_period"),
            ("walk: {step_height: 1.0e9}\n", "walk.step_height"),
            ("walk:\n  footsteps:\n" + "".join(
                f"    - {{side: {'left' if i % 2 == 0 else 'right'}, x: {0.2 * i:.1f}, "
                f"y: {0.09 if i % 2 == 0 else -0.09}}}\n" for i in range(1001)),
             "walk.footsteps")):
        add(f"scenario {text.strip()[:60]!r}", 6, says=says, **plan(scenario=text),
            timeout=30, quick=says == "walk.steps" and "999" in text)
    add("plan --steps 99999999999999999999", 6, says="--steps",
        argv=["plan", "--steps", "99999999999999999999", "--out", "out"])
    add("walk --steps 1001", 6, says="--steps",
        argv=["walk", "--steps", "1001", "--no-replay", "--out", "out"])
    add("plan --periodic --steps 0", 6, says="--steps", quick=True,
        argv=["plan", "--periodic", "--steps", "0", "--out", "out"])
    add("plan --periodic with walk.steps 0", 6, says="walk.steps", scenario=(
        "walk: {steps: 0}\n"), argv=["plan", "--periodic", "--scenario", "s.yaml",
                                     "--out", "out"])
    add("plan --dt 1e-300", 6, says="dt", argv=["plan", "--dt", "1e-300", "--out", "out"])
    add("dance --duration 1e-300 (a dance of no length)", 6, expect=0, timeout=120,
        argv=["dance", "--duration", "1e-300", "--no-replay", "--out", "out"])
    add("plan --dt 1e300", 6, expect=0, argv=["plan", "--steps", "1", "--dt", "1e300",
                                              "--out", "out"])
    add("dance --duration 1e9", 6, says="--duration", timeout=30,
        argv=["dance", "--duration", "1e9", "--no-replay", "--out", "out"])
    add("dance.duration 1.0e6", 6, says="dance.duration", scenario=(
        "dance: {duration: 1.0e6}\n"), argv=["dance", "--no-replay", "--scenario",
                                             "s.yaml", "--out", "out"])
    add("walk with plant.time_step 1e-9", 6, says="plant.time_step", scenario=(
        "plant: {time_step: 1.0e-9}\ncontrol_period: 0.005\n"), timeout=30,
        argv=["walk", "--steps", "1", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("walk with log_period 1e-9", 6, says="log_period", scenario=(
        "log_period: 1.0e-9\n"), timeout=30,
        argv=["walk", "--steps", "1", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("dance with 100000 waves", 6, says="s.yaml", setup=lambda d: (d / "s.yaml")
        .write_text("dance:\n  waves:\n" + "    - {joint: elbow}\n" * 100000),
        argv=["dance", "--duration", "0.2", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])

    # 7. Impossible runs reported as successes.
    for text, says in (
            ("gait: {half_step_width: 0.0}\n", "gait.half_step_width"),
            ("gait: {half_step_width: 0.05}\n", "gait.half_step_width"),
            ("gait: {step_period: 0.05, double_support_change_time: 0.01}\n",
             "gait.step_period"),
            ("gait: {step_period: 0.15, double_support_change_time: 0.01}\n",
             "gait.step_period"),
            ("walk: {sideways_step: -0.2}\n", "walk.sideways_step"),
            ("walk:\n  footsteps:\n    - {side: left, x: 0.0, y: -0.09}\n",
             "walk.footsteps[0]"),
            ("walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09}\n"
             "    - {side: right, x: 0.1, y: 0.05}\n", "walk.footsteps[1]"),
            ("gait: {half_step_length: 0.6}\nwalk: {step_height: 0.3}\n",
             "gait.step_period"),
            ("dance:\n  waves:\n    - {joint: elbow, amplitude: 10.0, period: 0.1}\n",
             "dance.waves"),
            ("dance:\n  waves:\n    - {joint: shoulder_roll, offset: 3.0}\n",
             "dance.waves")):
        command = "dance" if text.startswith("dance") else "plan"
        argv = (["dance", "--duration", "2", "--no-replay"] if command == "dance"
                else ["plan"] if "footsteps" in text else ["plan", "--steps", "4"])
        add(f"{command} {text.strip()[:70]!r}", 7, says=says, scenario=text,
            argv=argv + ["--scenario", "s.yaml", "--out", "out"],
            quick=says == "gait.half_step_width" and "0.0" in text)
    add("walk: the legs go limp (a fall)", 7, expect=1, says="fell", scenario=(
        FALLING + "walk: {initial_standing_time: 0.5}\n"), timeout=120,
        argv=["walk", "--steps", "1", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"], check=lambda d: "" if (d / "out" / "metrics.json")
        .is_file() else "no metrics.json")
    add("dance: the legs go limp (a fall)", 7, expect=1, says="fell", scenario=FALLING,
        timeout=120, argv=["dance", "--duration", "2", "--no-replay", "--scenario",
                           "s.yaml", "--out", "out"])
    add("dance --no-compensation: the legs go limp (a fall)", 7, expect=1, says="fell",
        scenario=FALLING, timeout=120, argv=["dance", "--duration", "2",
                                             "--no-compensation", "--no-replay",
                                             "--scenario", "s.yaml", "--out", "out"])
    add("walk: a 3000 N push (a fall)", 7, expect=1, says="fell", scenario=(
        "walk: {initial_standing_time: 0.3, push: {force: 3000.0, start_time: 0.2, "
        "duration: 0.2}}\n"), timeout=120,
        argv=["walk", "--steps", "1", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("walk: a 1e300 N push (the solver meets NaN)", 7, expect=1, says="failed",
        scenario="walk: {initial_standing_time: 0.2, final_standing_time: 0.2, push: "
                 "{force: 1e300, start_time: 0.1}}\n", timeout=120,
        argv=["walk", "--steps", "0", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("walk: plant.contact_model hydroelastic (no hydroelastic geometry)", 4,
        says="plant.contact_model", scenario="plant: {contact_model: hydroelastic}\n",
        argv=["walk", "--steps", "0", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("walk: TAMSI contact (the robot falls: an honest exit 1)", 7, expect=1,
        says="fell", timeout=120, scenario=(
            "plant: {discrete_contact_approximation: tamsi}\nwalk: "
            "{initial_standing_time: 0.5, final_standing_time: 0.2}\n"),
        argv=["walk", "--steps", "0", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])
    add("walk --feedforward-only with unstable gains", 4, says="controller.k_p[0]",
        scenario="controller: {k_p: [7.0, 1.8]}\n",
        argv=["walk", "--steps", "1", "--feedforward-only", "--no-replay",
              "--scenario", "s.yaml", "--out", "out"])
    add("walk.footsteps a kilometre away", 7, says="rad/s", scenario=(
        "walk:\n  footsteps:\n    - {side: left, x: 1000.0, y: 0.09}\n"),
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])
    add("a user's file inside an earlier output folder", 1, says="did not write",
        setup=user_file_in_output, argv=["plan", "--steps", "1", "--scenario",
                                         "out/s.yaml", "--out", "out"])
    add("report . inside the run folder", 1, expect=0, setup=earlier_log("dance"),
        argv=["report", "."], cwd="out")
    add("report on a plan folder", 3, says="log.npz", setup=plan_folder,
        argv=["report", "out"])
    add("robot.description: a damaged robot file", 4, says="robot.description",
        setup=lambda d: (d / "robot.yaml").write_text("legs: [1, 2\n"),
        scenario="robot: {description: robot.yaml}\n",
        argv=["plan", "--scenario", "s.yaml", "--out", "out"])
    add("--scenario is a robot description", 5, says="unknown scenario field",
        argv=["plan", "--scenario", str(REPO / "models" / "humanoid" / "robot.yaml"),
              "--out", "out"])
    add("iss --kp 1e300 --kc 1e301", 8, says="--kp",
        argv=["iss", "--kp", "1e300", "--kc", "1e301", "--out", "out"])
    add("iss --disturbance 1e300", 8, says="--disturbance",
        argv=["iss", "--kp", "3", "--kc", "6", "--disturbance", "1e300", "--out", "out"])
    add("bench --out /proc/x", 1, says="/proc", argv=["bench", "--quick", "--out",
                                                      "/proc/x"])
    add("walk --steps 0 (stands, valid)", 7, expect=0, timeout=120, scenario=(
        "walk: {initial_standing_time: 0.2, final_standing_time: 0.2}\n"),
        argv=["walk", "--steps", "0", "--no-replay", "--scenario", "s.yaml",
              "--out", "out"])

    # 8. Messages that name the wrong thing (and command-line values).
    for argv, says in (
            (["dance", "--duration", "inf", "--out", "out"], "'inf'"),
            (["dance", "--duration", "nan", "--out", "out"], "'nan'"),
            (["dance", "--duration", "-1", "--out", "out"], "--duration"),
            (["plan", "--dt", "inf", "--out", "out"], "--dt"),
            (["plan", "--dt", "-0.1", "--out", "out"], "--dt"),
            (["plan", "--steps", "-1", "--out", "out"], "--steps"),
            (["plan", "--steps", "2.0", "--out", "out"], "--steps"),
            (["plan", "--steps", "", "--out", "out"], "--steps"),
            (["iss", "--kp", "inf", "--kc", "6", "--out", "out"], "--kp"),
            (["iss", "--kp", "3", "--out", "out"], "--kc"),
            (["iss", "--kp", "3", "--kc", "6", "--disturbance", "-1", "--out", "out"],
             "--disturbance"),
            (["iss", "--kp", "3", "--kc", "6", "--axis", "z", "--out", "out"], "--axis"),
            (["walk", "--out"], "--out"),
            (["fly", "--out", "out"], "'fly'"),
            ([], "command"),
            (["report"], "dir"),
            (["report", "nowhere"], "nowhere")):
        add("drake-walk " + " ".join(repr(a) if a == "" else a for a in argv), 8,
            says=says, argv=argv, quick=argv[:2] == ["dance", "--duration"] and
            argv[2] == "inf")
    for text, says in (
            ("walk: {sideways_step: 0.6}\n", "walk.sideways_step"),
            ("walk: {yaw_per_step: 1.0}\n", "walk.yaw_per_step"),
            ("walk: {yaw_per_step: .inf}\n", "walk.yaw_per_step"),
            ("walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09}\n"
             "    - {side: left, x: 0.3, y: 0.09}\n", "walk.footsteps[1].side = 'left'"),
            ("walk:\n  footsteps:\n    - {side: LEFT, x: 0.1, y: 0.09}\n",
             "walk.footsteps[0].side = 'LEFT'"),
            ("walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09, yaw: 2.0}\n",
             "walk.footsteps[0].yaw"),
            ("walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09, z: 1.0}\n",
             "walk.footsteps[0].z"),
            ("walk: {initial_standing_time: -1.0}\n", "walk.initial_standing_time"),
            ("walk: {push: {duration: 0.0, force: 10.0}}\n", "walk.push"),
            ("dance:\n  waves:\n    - {joint: knee}\n", "dance.waves[0].joint"),
            ("dance: {ramp_time: 7.0}\n", "dance.ramp_time"),
            ("gait: {double_support_change_time: 0.5}\n",
             "gait.double_support_change_time")):
        add(f"scenario {text.strip()[:70]!r}", 8, says=says, **plan(scenario=text))
    # 9. Robot descriptions (--robot FILE.yaml) and the models they point to.
    for name, (description, model, command, says) in broken_robots().items():
        argv = ([command, "--steps", "1", "--dt", "0.1"] if command == "plan"
                else [command, "--duration", "1", "--no-replay"])
        add(f"--robot: {name}", 9, says=says, argv=argv + ["--robot", "robot.yaml",
                                                           "--out", "out"],
            setup=lambda d, t=description, m=model: write_robot(d, t, m),
            quick=name == "billion laughs")
    add("--robot: a model that is a folder", 9, says="is a folder",
        setup=lambda d: ((d / "f.urdf").mkdir(), write_robot(
            d, replace_once(HUMANOID_MODEL, "f.urdf"), None)),
        argv=["plan", "--robot", "robot.yaml", "--out", "out"])
    add("--robot: an unreadable file:// model", 9, says="cannot read it", as_nobody=True,
        setup=lambda d: (write_robot(d, None, HUMANOID_URDF), (d / "m.urdf").chmod(0),
                         write_robot(d, replace_once(HUMANOID_MODEL, (d / "m.urdf")
                                                     .as_uri()), None)),
        argv=["plan", "--robot", "robot.yaml", "--out", "out"])
    add("walk --steps 2 with walk.footsteps", 8, says="--steps", scenario=(
        "walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09}\n"),
        argv=["plan", "--steps", "2", "--scenario", "s.yaml", "--out", "out"])
    add("plan --periodic with walk.yaw_per_step", 8, says="walk.yaw_per_step",
        scenario="walk: {yaw_per_step: 0.1}\n",
        argv=["plan", "--periodic", "--scenario", "s.yaml", "--out", "out"])
    return c


def run_case(case: Case, root: Path) -> dict:
    folder = Path(tempfile.mkdtemp(dir=root))
    os.chmod(folder, 0o777)
    if case.scenario is not None:
        (folder / "s.yaml").write_text(case.scenario)
    if case.setup is not None:
        case.setup(folder)
    prefix = NOBODY if case.as_nobody and os.getuid() == 0 else []
    if case.as_nobody and os.getuid() != 0 and not prefix:
        pass  # already an ordinary user: the permission test holds as is
    argv = prefix + [PYTHON, "-m", "drake_walk.cli", *case.argv]
    before = snapshot(folder)
    start = time.perf_counter()
    process = subprocess.Popen(argv, cwd=folder / case.cwd, env=_env(), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    hang = False
    try:
        if case.signal_after is not None:
            try:
                out, err = process.communicate(timeout=case.signal_after)
            except subprocess.TimeoutExpired:
                process.send_signal(case.signal_number)
                out, err = process.communicate(timeout=case.timeout)
        else:
            out, err = process.communicate(timeout=case.timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        hang = True
    seconds = time.perf_counter() - start
    code = process.returncode
    # Drake's own log lines (Meshcat's address, a deprecated option the user chose)
    # are not our messages.
    lines = [line for line in err.splitlines()
             if line.strip() and not line.startswith(("INFO:drake:", "WARNING:drake:"))]
    problem = ""
    if hang:
        verdict = "hang"
    elif "Traceback" in err or "Traceback" in out:
        verdict = "traceback"
    elif code == 0 and case.or_same_figures:
        problem = same_figures(case.or_same_figures)(folder)
        verdict = "wrong" if problem else "clean"
    elif code == 0 and case.expect != 0:
        verdict = "silent success"
    elif code != case.expect:
        verdict = "wrong"
        problem = f"exit {code}, expected {case.expect}"
    elif case.expect != 0 and len(lines) != 1:
        verdict = "wrong"
        problem = f"{len(lines)} stderr lines"
    elif case.says and case.expect != 0 and case.says not in err:
        verdict = "wrong"
        problem = f"does not say {case.says!r}"
    else:
        verdict = "clean"
    if verdict == "clean" and code != 0:
        problem = case.check(folder) if case.check else ""
        if not problem and case.expect == 2 and snapshot(folder) != before:
            changed = sorted(set(snapshot(folder).items()) ^ set(before.items()))
            problem = f"wrote or changed {[name for name, _ in changed][:3]}"
        if problem:
            verdict = "wrong"
    elif verdict == "clean" and case.check:
        problem = case.check(folder)
        verdict = "wrong" if problem else verdict
    shown = "TRACEBACK: " + lines[-1] if verdict == "traceback" and lines else (
        lines[-1] if lines else (out.strip().splitlines() or [""])[-1])
    return dict(name=case.name, group=case.group, expect=case.expect, code=code,
                verdict=verdict, line=shown[:160], problem=problem, seconds=seconds)


def table(results: list[dict]) -> str:
    rows = ["| # | class | input | expected | exit | verdict | stderr (last line) | s |",
            "|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(results, 1):
        cell = r["line"].replace("|", "\\|")
        if r["problem"]:
            cell = f"**{r['problem']}**: {cell}"
        rows.append(f"| {i} | {r['group']} | `{r['name'][:70]}` | {r['expect']} | "
                    f"{r['code']} | {r['verdict']} | {cell} | {r['seconds']:.1f} |")
    counts = {}
    for r in results:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    clean_1 = sum(r["verdict"] == "clean" and r["expect"] == 1 for r in results)
    clean_2 = sum(r["verdict"] == "clean" and r["expect"] == 2 for r in results)
    clean_0 = sum(r["verdict"] == "clean" and r["expect"] == 0 for r in results)
    clean_sig = sum(r["verdict"] == "clean" and r["expect"] > 2 for r in results)
    summary = (
        f"{len(results)} inputs: {counts.get('clean', 0)} clean "
        f"({clean_2} refused in one line with exit 2, {clean_1} failed runs with exit 1, "
        f"{clean_sig} interrupted with exit 130/143, {clean_0} odd but valid inputs that "
        f"run with exit 0); {counts.get('traceback', 0)} traceback, "
        f"{counts.get('hang', 0)} hang, {counts.get('silent success', 0)} silent "
        f"success, {counts.get('wrong', 0)} wrong")
    return summary + "\n\n" + "\n".join(rows) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="hostile_inputs", help="output folder")
    parser.add_argument("--quick", action="store_true",
                        help="a dozen fast inputs (for tests)")
    parser.add_argument("--only", default="", help="run the inputs whose name holds this")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    chosen = [c for c in cases() if (c.quick or not args.quick) and args.only in c.name]
    with tempfile.TemporaryDirectory(prefix="hostile-") as tmp:
        root = Path(tmp)
        os.chmod(root, 0o755)
        results = []
        for case in chosen:
            results.append(run_case(case, root))
            r = results[-1]
            print(f"{len(results):3d} {r['verdict']:15s} {r['code']!s:>4} "
                  f"{r['seconds']:5.1f}s {r['name'][:60]}: {r['problem']} {r['line'][:100]}",
                  flush=True)
    text = table(results)
    (out / "hostile_inputs.md").write_text("# Hostile inputs against the drake-walk CLI\n\n"
                                           + text)
    print()
    print(text.split("\n", 1)[0])


if __name__ == "__main__":
    main()
