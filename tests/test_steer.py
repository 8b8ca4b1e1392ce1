"""`drake-walk steer` without a browser: the test sets the Meshcat sliders."""

import json
import math

import msgpack
import numpy as np
import pytest
from pydrake.geometry import StartMeshcat
from pydrake.systems.analysis import Simulator

from drake_walk.analysis.report import load_log
from drake_walk.runs.steer import run_steer
from drake_walk.cli import main
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.scenario import Scenario, load_scenario
from drake_walk.systems.meshcat_walk_command import STOP_BUTTON, MeshcatWalkCommand

FORWARD, LATERAL, YAW = "forward [m/s]", "lateral [m/s]", "yaw rate [rad/s]"
BOUNDS = [[-0.11, -0.06, -0.42], [0.22, 0.06, 0.42]]


@pytest.fixture(scope="module")
def meshcat():
    return StartMeshcat()


def test_sliders_set_the_command_and_space_stops(meshcat):
    source = MeshcatWalkCommand(meshcat, BOUNDS)
    simulator = Simulator(source)
    meshcat.SetSliderValue(FORWARD, 0.2)
    meshcat.SetSliderValue(YAW, -0.3)
    simulator.AdvanceTo(0.1)
    command = source.get_output_port().Eval(simulator.get_context())
    np.testing.assert_allclose(command, [0.2, 0.0, -0.3])
    # The sliders span the limits (on their step grid): 1 m/s is held at 0.22.
    meshcat.SetSliderValue(FORWARD, 1.0)
    assert meshcat.GetSliderValue(FORWARD) == pytest.approx(0.22)
    # Space (the stop button) puts every slider back to zero: a click as the browser
    # sends it.
    meshcat._InjectWebsocketMessage(msgpack.packb({"type": "button", "name": STOP_BUTTON}))
    simulator.AdvanceTo(0.2)
    command = source.get_output_port().Eval(simulator.get_context())
    np.testing.assert_allclose(command, [0.0, 0.0, 0.0])
    assert meshcat.GetSliderValue(YAW) == 0.0
    source.remove_controls()
    assert FORWARD not in meshcat.GetSliderNames()


def test_steer_walks_where_the_sliders_say_then_stops(meshcat, tmp_path):
    def drive(simulator, t):
        if t < 2.0:
            meshcat.SetSliderValue(FORWARD, 0.2)
        else:
            meshcat.SetSliderValue(FORWARD, 0.0)

    out = tmp_path / "steer"
    metrics = run_steer(Scenario(), out_dir=out, duration=5.0, meshcat=meshcat,
                        on_slice=drive)
    assert not metrics["fell"]
    assert metrics["sim_time_s"] == pytest.approx(5.0)
    assert metrics["steps_completed"] == metrics["steps_planned"] >= 3
    assert metrics["distance_travelled_m"] > 0.2
    assert metrics["steps_after_stop"] <= 2
    log = load_log(out)
    assert np.max(log["walk_command"][:, 0]) == pytest.approx(0.2)
    assert json.loads((out / "metrics.json").read_text())["fell"] is False
    for name in ("replay.html", "top_view.png", "log.npz"):
        assert (out / name).stat().st_size > 0


def test_steer_command_line_runs_for_its_duration(tmp_path, capfd):
    out = tmp_path / "s"
    code = main(["steer", "--duration", "0.3", "--out", str(out)])
    _, err = capfd.readouterr()
    assert code == 0, err
    assert "Space stops" in err
    assert json.loads((out / "metrics.json").read_text())["sim_time_s"] == pytest.approx(0.3)


def test_steer_walks_up_a_known_ramp(meshcat, tmp_path):
    """`steer` on known terrain: the landings on the ramp, the CoM up with them."""
    scenario = load_scenario(scenarios_dir() / "steered_ramp.yaml")
    scenario.walk.commands = []  # the sliders steer
    scenario.ground.ramps[0].start = 0.3

    def drive(simulator, t):
        meshcat.SetSliderValue(FORWARD, 0.15 if t < 6.0 else 0.0)

    out = tmp_path / "steer_ramp"
    metrics = run_steer(scenario, out_dir=out, duration=9.0, meshcat=meshcat,
                        on_slice=drive, realtime_rate=0.0)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"] >= 5
    assert metrics["replans_refused"] == 0
    log = load_log(out)
    rise = math.tan(math.radians(5.0)) * (log["footsteps"][-2:, 1].mean() - 0.3)
    assert rise > 0.03
    assert log["com_desired"][-1, 2] == pytest.approx(scenario.gait.com_height + rise,
                                                      abs=0.005)
