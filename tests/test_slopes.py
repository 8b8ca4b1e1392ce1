"""Walking across an unknown slope: the ground tilted under the robot, the controller
told nothing about it.

A robot standing on a plane slope with stiff joints leans with it: anchored at the
planned flat sole, the CoM estimate misses the CoM by about the slope times the CoM
height, and the controller turns that into a downhill offset until the ZMP reaches the
sole's edge (the humanoid falls on a 2 degree side slope). Anchored at the sole as the
IMU measures it tilted (robot.com_estimate_sole_tilt, the default), it walks 3 degrees.
The per-robot targets (+-3 degrees about x and y, every bundled robot) are in the
README; the estimator alone is checked in tests/test_estimators.py.
"""

import numpy as np
import pytest

from drake_walk.analysis.report import load_log
from drake_walk.runs.walk import run_walk
from drake_walk.config.scenario import default_scenario


def _side_slope(degrees, see_the_tilt):
    scenario = default_scenario("humanoid")
    scenario.ground.tilt_degrees = [degrees, 0.0]
    scenario.robot.com_estimate_sole_tilt = see_the_tilt
    return scenario


@pytest.mark.slow
def test_the_humanoid_walks_across_a_3_degree_side_slope(tmp_path):
    """10 steps across 3 degrees about x: every step lands and the CoM estimate stays
    within 1 cm RMS of the true CoM sideways (measured 0.3 cm); anchored flat, the
    estimate is 3.6 cm off from the start and the walk falls."""
    metrics = run_walk(_side_slope(3.0, True), tmp_path / "seen", replay=False)
    assert metrics["steps_completed"] == 10 and not metrics["fell"]
    log = load_log(tmp_path / "seen")
    error = log["com_estimated"][:, 1] - log["com_measured"][:, 1]
    assert np.sqrt(np.mean(error ** 2)) < 0.01
    assert max(metrics["zmp_rms_error_m"]) < 0.04  # measured 1.7, 2.0 cm

    blind = run_walk(_side_slope(3.0, False), tmp_path / "blind", replay=False)
    assert blind["fell"] and blind["steps_completed"] < 10
    log = load_log(tmp_path / "blind")
    early = log["t"] < 1.0  # standing, before the first step
    miss = log["com_estimated"][early, 1] - log["com_measured"][early, 1]
    assert np.mean(np.abs(miss)) == pytest.approx(0.687 * np.sin(np.radians(3.0)),
                                                   rel=0.15)
