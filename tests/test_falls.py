"""What a fall is, judged in one place, and the verdict of every bundled robot's
default walk and dance through the command line."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drake_walk.analysis.falls import (
    FALL_COM_DROP_SHARE,
    FALL_TILT,
    body_tilt,
    first_fall,
    run_fall,
)
from drake_walk.robots import bundled_robots

REPO = Path(__file__).resolve().parent.parent


def test_body_tilt_of_upright_and_tilted_bodies():
    angle = 0.4
    about_x = [math.cos(angle / 2), math.sin(angle / 2), 0.0, 0.0]
    about_z = [math.cos(1.0), 0.0, 0.0, math.sin(1.0)]  # yaw is not tilt
    assert body_tilt(np.array([about_x, about_z, [1, 0, 0, 0]])) == pytest.approx(
        [angle, 0.0, 0.0], abs=1e-12)


def test_a_squat_is_not_a_fall_and_each_criterion_fires_with_its_value():
    t = np.linspace(0.0, 1.0, 11)
    leg = 0.7
    still = np.zeros(11)
    assert first_fall(t, still, still, still, leg) is None  # the CoM held: no fall
    drop = np.where(t >= 0.5, 0.2, 0.0)
    fall = first_fall(t, drop, still, still, leg)
    assert (fall.criterion, fall.time, fall.value) == ("CoM drop", 0.5, 0.2)
    assert fall.limit == pytest.approx(FALL_COM_DROP_SHARE * leg)
    tilt = np.where(t >= 0.3, FALL_TILT + 0.1, 0.0)
    assert first_fall(t, drop, tilt, still, leg).criterion == "body tilt"  # earlier
    contact = np.where(t >= 0.2, 1.0, 0.0)
    fall = first_fall(t, drop, tilt, contact, leg)
    assert (fall.criterion, fall.time) == ("non-sole contact", 0.2)
    assert "touched the ground" in fall.describe()


def test_a_run_stopped_by_the_monitor_fell_even_between_samples():
    t = np.linspace(0.0, 1.0, 5)
    com = np.tile([0.0, 0.0, 0.7], (5, 1))
    upright = np.tile([1.0, 0.0, 0.0, 0.0], (5, 1))
    kept = run_fall(t, com, np.full(5, 0.7), np.zeros(5), upright, None, 0.7, False)
    assert not kept["fell"] and kept["fall"] is None
    stopped = run_fall(t, com, np.full(5, 0.7), np.zeros(5), upright, None, 0.7, True)
    assert stopped["fell"] and stopped["fall"]["criterion"] == "stopped early"


def _readme_figures(row_name: str) -> dict:
    """The README table's row `row_name`: robot -> its cell."""
    lines = (REPO / "README.md").read_text().splitlines()
    header = next(line for line in lines if line.startswith("| figure |"))
    robots = [cell.strip() for cell in header.strip("|").split("|")][1:-1]
    row = next(line for line in lines if line.startswith(f"| {row_name} |"))
    cells = [cell.strip() for cell in row.strip("|").split("|")][1:]
    return dict(zip(robots, cells))


def _cli(args, tmp_path):
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "drake_walk.cli", *args, "--no-replay",
                             "--out", str(out)], capture_output=True, text=True,
                            timeout=900, cwd=tmp_path)
    metrics = json.loads((out / "metrics.json").read_text()) if (
        out / "metrics.json").is_file() else None
    return result, metrics


@pytest.mark.parametrize("robot", sorted(bundled_robots()))
def test_the_default_walk_of_every_bundled_robot_stands_and_matches_the_readme(
        robot, tmp_path):
    result, metrics = _cli(["walk", "--robot", robot], tmp_path)
    assert result.returncode == 0, result.stderr
    assert metrics["steps_completed"] == metrics["steps_planned"] == 10
    stated = _readme_figures("walk: ZMP RMS error x, y")[robot]  # e.g. "1.68, 1.52 cm"
    figures = [float(v) for v in re.findall(r"[\d.]+", stated)]
    # The README gives centimetres to 2 decimals; the walk is deterministic.
    assert np.abs(100 * np.array(metrics["zmp_rms_error_m"]) - figures).max() <= 0.0051


@pytest.mark.parametrize("robot", sorted(bundled_robots()))
def test_the_default_dance_of_every_bundled_robot_stands_and_matches_the_readme(
        robot, tmp_path):
    result, metrics = _cli(["dance", "--robot", robot], tmp_path)
    assert result.returncode == 0, result.stderr
    assert not metrics["fell"] and metrics["fall"] is None
    stated = _readme_figures("dance: CoM, largest horizontal deviation")[robot]
    (figure,) = [float(v) for v in re.findall(r"[\d.]+", stated)]
    assert abs(1000 * metrics["com_max_horizontal_deviation_m"] - figure) <= 0.0051


def test_a_walk_pushed_over_falls_and_exits_1_naming_the_criterion(tmp_path):
    scenario = tmp_path / "push.yaml"
    scenario.write_text("walk:\n  steps: 4\n  push: {force: 1.0e6, start_time: 2.0, "
                        "duration: 0.1}\n")
    result, metrics = _cli(["walk", "--scenario", str(scenario)], tmp_path)
    assert result.returncode == 1
    assert metrics["fell"] and metrics["fall"]["criterion"] in (
        "non-sole contact", "CoM drop", "body tilt", "stopped early")
    assert "the robot fell: " in result.stderr and "limit" in result.stderr or (
        "touched the ground" in result.stderr)
