"""The `drake-walk` command line: bad input is one line and exit 2; good runs write files.

Bad input runs twice: in-process through `drake_walk.cli.main` (with capfd, which also
catches what Drake's C++ logging writes to file descriptor 2) and through the installed
console script in a subprocess, as a user would run it.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.cli import main
from drake_walk.gait.parameters import GaitParameters, natural_frequency
from drake_walk.gait.periodic import periodic_reference
from drake_walk.config.scenario import Scenario

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def console_script() -> str:
    """The installed `drake-walk` entry point beside this interpreter."""
    path = shutil.which("drake-walk", path=os.path.dirname(sys.executable))
    if path is None:
        path = shutil.which("drake-walk")
    assert path is not None, "the drake-walk console script is not installed"
    return path


def run_main(argv, capfd):
    """(exit code, stdout, stderr) of main(argv), argparse's SystemExit included."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as e:
        code = e.code
    out, err = capfd.readouterr()
    return code, out, err


def run_console(argv, cwd):
    result = subprocess.run([console_script(), *[str(a) for a in argv]], cwd=cwd,
                            capture_output=True, text=True, timeout=300)
    return result.returncode, result.stdout, result.stderr


def snapshot(folder: Path) -> dict:
    """Every path under `folder` with the bytes of each file."""
    tree = {}
    for path in sorted(folder.rglob("*")):
        tree[path.relative_to(folder).as_posix()] = (
            path.read_bytes() if path.is_file() else None)
    return tree


# ----- bad input --------------------------------------------------------------------
#
# Each case prepares files under `tmp` and returns (argv, text the error line must
# contain). The output folder is always tmp/"out"; it must not appear, and nothing else
# under tmp may change.

def _yaml(tmp, text):
    path = tmp / "scenario.yaml"
    path.write_text(text)
    return path


def _plan_missing_scenario(tmp):
    return ["plan", "--scenario", tmp / "missing.yaml", "--out", tmp / "out"], \
        "missing.yaml"


def _plan_not_yaml(tmp):
    return ["plan", "--scenario", _yaml(tmp, "gait: [1, 2\n  : }\n"), "--out",
            tmp / "out"], "not valid YAML"


def _plan_bad_t_d(tmp):
    path = _yaml(tmp, "gait:\n  double_support_change_time: 0.6\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], \
        "gait.double_support_change_time = 0.6"


def _plan_bad_com_height(tmp):
    path = _yaml(tmp, "gait:\n  com_height: -0.687\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], "gait.com_height = -0.687"


def _plan_unknown_field(tmp):
    path = _yaml(tmp, "gait:\n  step_periods: 1.0\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], "gait.step_periods"


def _plan_non_alternating_footsteps(tmp):
    path = _yaml(tmp, "walk:\n  footsteps:\n    - {side: left, x: 0.1, y: 0.09}\n"
                      "    - {side: left, x: 0.3, y: 0.09}\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], "alternate"


def _plan_footsteps_not_a_list(tmp):
    path = _yaml(tmp, "walk:\n  footsteps: 3\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], "walk.footsteps"


def _plan_dt_zero(tmp):
    return ["plan", "--dt", "0", "--out", tmp / "out"], "--dt"


def _plan_dt_not_a_number(tmp):
    return ["plan", "--dt", "fast", "--out", tmp / "out"], "'fast'"


def _plan_dt_nan(tmp):
    return ["plan", "--dt", "nan", "--out", tmp / "out"], "--dt"


def _plan_dt_tiny(tmp):
    # Positive, but 1e300 samples: a bound on the sample count must refuse it in one line
    # (not a MemoryError or ValueError traceback after numpy tries).
    return ["plan", "--dt", "1e-300", "--out", tmp / "out"], "dt"


def _plan_steps_negative(tmp):
    return ["plan", "--steps", "-1", "--out", tmp / "out"], "--steps"


def _plan_steps_fraction(tmp):
    return ["plan", "--steps", "2.5", "--out", tmp / "out"], "'2.5'"


def _plan_without_out(tmp):
    return ["plan"], "--out"


def _plan_unknown_option(tmp):
    return ["plan", "--fast", "--out", tmp / "out"], "--fast"


def _no_command(tmp):
    return [], "command"


def _unknown_command(tmp):
    return ["fly", "--out", tmp / "out"], "'fly'"


def _plan_out_is_a_file(tmp):
    (tmp / "out").write_text("a file of mine\n")
    return ["plan", "--out", tmp / "out"], "existing file"


def _plan_out_is_a_foreign_folder(tmp):
    (tmp / "out").mkdir()
    (tmp / "out" / "thesis.tex").write_text("precious\n")
    return ["plan", "--out", tmp / "out"], "not written by drake-walk"


def _earlier_output(tmp):
    """tmp/out as an earlier drake-walk run left it."""
    from drake_walk.runs.output_folder import atomic_output_dir
    with atomic_output_dir(tmp / "out") as staging:
        (staging / "plan.npz").write_bytes(b"an earlier run's bytes")


def _plan_bad_input_over_an_earlier_output(tmp):
    _earlier_output(tmp)
    path = _yaml(tmp, "gait:\n  half_step_width: -0.09\n")
    return ["plan", "--scenario", path, "--out", tmp / "out"], "gait.half_step_width"


def _dance_bad_input_over_an_earlier_output(tmp):
    _earlier_output(tmp)
    path = _yaml(tmp, "dance:\n  com_gain: -1.0\n")
    return ["dance", "--scenario", path, "--out", tmp / "out"], "dance.com_gain"


def _dance_duration_zero(tmp):
    return ["dance", "--duration", "0", "--out", tmp / "out"], "--duration"


def _dance_duration_negative(tmp):
    return ["dance", "--duration", "-1", "--out", tmp / "out"], "--duration"


def _dance_bad_wave(tmp):
    path = _yaml(tmp, "dance:\n  waves:\n    - {joint: knee, amplitude: 0.5}\n")
    return ["dance", "--scenario", path, "--out", tmp / "out"], "dance.waves[0].joint"


def _dance_bad_ramp(tmp):
    path = _yaml(tmp, "dance:\n  ramp_time: 0.0\n")
    return ["dance", "--scenario", path, "--out", tmp / "out"], "dance.ramp_time"


def _dance_out_is_a_file(tmp):
    (tmp / "out").write_text("a file of mine\n")
    return ["dance", "--duration", "0.2", "--no-replay", "--out", tmp / "out"], \
        "existing file"


def _report_missing_folder(tmp):
    return ["report", tmp / "out"], "log.npz"


def _report_folder_without_log(tmp):
    (tmp / "out").mkdir()
    (tmp / "out" / "notes.txt").write_text("mine\n")
    return ["report", tmp / "out"], "log.npz"


def _report_foreign_log(tmp):
    (tmp / "out").mkdir()
    np.savez(tmp / "out" / "log.npz", t=np.arange(3.0))
    return ["report", tmp / "out"], "not a drake-walk run log"


def _diagrams_bad_scenario(tmp):
    path = _yaml(tmp, "gait:\n  step_period: -1.0\n")
    return ["diagrams", "--scenario", path, "--out", tmp / "out"], "gait.step_period"


BAD_INPUTS = [
    _plan_missing_scenario, _plan_not_yaml, _plan_bad_t_d, _plan_bad_com_height,
    _plan_unknown_field, _plan_non_alternating_footsteps, _plan_footsteps_not_a_list,
    _plan_dt_zero, _plan_dt_not_a_number, _plan_dt_nan, _plan_dt_tiny,
    _plan_steps_negative,
    _plan_steps_fraction, _plan_without_out, _plan_unknown_option, _no_command,
    _unknown_command, _plan_out_is_a_file, _plan_out_is_a_foreign_folder,
    _plan_bad_input_over_an_earlier_output, _dance_bad_input_over_an_earlier_output,
    _dance_duration_zero, _dance_duration_negative, _dance_bad_wave, _dance_bad_ramp,
    _dance_out_is_a_file, _report_missing_folder, _report_folder_without_log,
    _report_foreign_log, _diagrams_bad_scenario,
]


def _assert_one_line_error(code, out, err, expected):
    assert code == 2, f"exit code {code}; stderr: {err!r}"
    assert "Traceback" not in err and "Traceback" not in out
    assert err.endswith("\n") and err.count("\n") == 1, \
        f"stderr must be exactly one line, got {err!r}"
    assert expected in err, f"{expected!r} not in {err!r}"
    assert "error" in err


@pytest.mark.parametrize("case", BAD_INPUTS, ids=lambda f: f.__name__.lstrip("_"))
def test_bad_input_in_process(case, tmp_path, capfd):
    argv, expected = case(tmp_path)
    existed = (tmp_path / "out").exists()
    before = snapshot(tmp_path)
    code, out, err = run_main(argv, capfd)
    _assert_one_line_error(code, out, err, expected)
    assert (tmp_path / "out").exists() == existed
    assert snapshot(tmp_path) == before  # nothing created, nothing changed


@pytest.mark.parametrize("case", BAD_INPUTS, ids=lambda f: f.__name__.lstrip("_"))
def test_bad_input_console_script(case, tmp_path):
    argv, expected = case(tmp_path)
    existed = (tmp_path / "out").exists()
    before = snapshot(tmp_path)
    code, out, err = run_console(argv, cwd=tmp_path)
    _assert_one_line_error(code, out, err, expected)
    assert (tmp_path / "out").exists() == existed
    assert snapshot(tmp_path) == before


def test_help_exits_zero(capfd):
    for argv in (["--help"], ["plan", "--help"], ["dance", "--help"], ["report", "--help"],
                 ["diagrams", "--help"]):
        code, out, err = run_main(argv, capfd)
        assert code == 0 and "usage" in out and err == ""


# ----- good runs: drake-walk plan ---------------------------------------------------

def _load(folder):
    with np.load(folder / "plan.npz", allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


def _assert_zmp_equation(arrays):
    # Eq. (1)-(2): p = c - cddot / omega_n^2 holds exactly on every closed-form segment
    # (in double support p = c and cddot = 0); 1e-9 m is round-off with margin.
    w = float(arrays["omega_n"])
    residual = arrays["zmp_desired"] - (
        arrays["com_desired"][:, :2] - arrays["com_acceleration_desired"][:, :2] / w**2)
    assert np.abs(residual).max() < 1e-9


def test_plan_writes_the_arrays_and_plots(tmp_path, capfd):
    out = tmp_path / "plan"
    code, _, err = run_main(["plan", "--steps", "4", "--out", out], capfd)
    assert code == 0, err
    assert {"plan.npz", "plan_top_view.png", "plan_zmp_com.png"} <= {
        p.name for p in out.iterdir()}
    for png in ("plan_top_view.png", "plan_zmp_com.png"):
        assert (out / png).read_bytes()[:8] == PNG_MAGIC
    arrays = _load(out)
    assert sorted(arrays) == sorted([
        "t", "zmp_desired", "com_desired", "com_velocity_desired",
        "com_acceleration_desired", "footsteps", "omega_n"])
    n = len(arrays["t"])
    assert arrays["zmp_desired"].shape == (n, 2)
    for name in ("com_desired", "com_velocity_desired", "com_acceleration_desired"):
        assert arrays[name].shape == (n, 3), name
    assert arrays["footsteps"].shape == (2 + 4, 4)  # the initial feet, then 4 landings
    assert float(arrays["omega_n"]) == pytest.approx(natural_frequency(0.687), rel=1e-15)
    assert_allclose(arrays["com_desired"][:, 2], 0.687, rtol=0, atol=0)
    _assert_zmp_equation(arrays)
    # The samples are the plan's, from rest to rest.
    _, plan = make_gait_plan(Scenario(), 4)
    assert arrays["t"][0] == 0.0 and arrays["t"][-1] == pytest.approx(plan.duration)
    assert_allclose(arrays["com_desired"], plan.com(arrays["t"]), rtol=0, atol=1e-15)
    assert_allclose(arrays["com_velocity_desired"][[0, -1]], 0.0, atol=1e-12)


@pytest.mark.parametrize("dt", [0.02, 0.001])
def test_plan_respects_dt(tmp_path, capfd, dt):
    code, _, err = run_main(["plan", "--steps", "2", "--dt", dt, "--out", tmp_path / "p"],
                            capfd)
    assert code == 0, err
    arrays = _load(tmp_path / "p")
    assert_allclose(np.diff(arrays["t"]), dt, rtol=1e-9)
    _, plan = make_gait_plan(Scenario(), 2)
    assert plan.duration - dt < arrays["t"][-1] <= plan.duration
    _assert_zmp_equation(arrays)


def test_plan_periodic_is_the_papers_solution(tmp_path, capfd):
    code, _, err = run_main(["plan", "--periodic", "--steps", "3", "--out", tmp_path / "p"],
                            capfd)
    assert code == 0, err
    arrays = _load(tmp_path / "p")
    gait = GaitParameters()
    t = arrays["t"]
    assert t[0] == 0.0 and t[-1] < 3 * gait.step_period
    assert_allclose(np.diff(t), 0.005, rtol=1e-9)  # the default --dt
    expected = periodic_reference(gait, t)
    assert_allclose(arrays["zmp_desired"], expected.zmp, rtol=0, atol=1e-15)
    assert_allclose(arrays["com_desired"][:, :2], expected.com, rtol=0, atol=1e-15)
    assert_allclose(arrays["com_velocity_desired"][:, :2], expected.com_velocity,
                    rtol=0, atol=1e-15)
    assert arrays["footsteps"].shape == (3, 4)
    _assert_zmp_equation(arrays)
    # Period k is period 0 shifted by 2 B k in x, with y's sign alternating (Sec. III).
    per_period = int(round(gait.step_period / 0.005))
    com = arrays["com_desired"]
    first = com[:per_period]
    for k in (1, 2):
        shifted = com[k * per_period:(k + 1) * per_period]
        assert_allclose(shifted[:, 0], first[:, 0] + 2 * gait.half_step_length * k,
                        atol=1e-12)
        assert_allclose(shifted[:, 1], (-1) ** k * first[:, 1], atol=1e-12)
    # It starts moving (cdot_x(0) = K_x / t_d), unlike the standing-start plan.
    assert arrays["com_velocity_desired"][0, 0] > 0.1


def test_plan_replaces_its_earlier_output(tmp_path, capfd):
    out = tmp_path / "p"
    assert run_main(["plan", "--steps", "1", "--dt", "0.1", "--out", out], capfd)[0] == 0
    (out / "plan.npz").rename(out / "stale.npz")
    # As if the earlier run had written stale.npz (its marker lists what it wrote; a
    # file it did not write is the user's, and the next run refuses to delete it).
    from drake_walk.runs.output_folder import MARKER_NAME
    with open(out / MARKER_NAME, "a") as marker:
        marker.write("stale.npz\n")
    assert run_main(["plan", "--steps", "1", "--dt", "0.05", "--out", out], capfd)[0] == 0
    assert not (out / "stale.npz").exists()
    assert_allclose(np.diff(_load(out)["t"]), 0.05, rtol=1e-9)


def test_plan_with_a_scenario_file(tmp_path, capfd):
    path = tmp_path / "s.yaml"
    path.write_text("gait:\n  half_step_length: 0.15\nwalk:\n  steps: 3\n")
    assert run_main(["plan", "--scenario", path, "--out", tmp_path / "p"], capfd)[0] == 0
    footsteps = _load(tmp_path / "p")["footsteps"]
    assert footsteps.shape == (5, 4)
    assert footsteps[2:, 1].max() == pytest.approx(3 * 0.15)  # the landings' x


def test_plan_console_script(tmp_path):
    code, out, err = run_console(["plan", "--steps", "2", "--out", "p"], cwd=tmp_path)
    assert code == 0, err
    assert "Traceback" not in err
    assert (tmp_path / "p" / "plan.npz").is_file()
    _assert_zmp_equation(_load(tmp_path / "p"))
