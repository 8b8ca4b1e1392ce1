"""Walks steered by commands: the scenario's walk.commands, the commanded
footstep planner as a system, and closed-loop runs measured from the true state."""

import json
import logging
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_walk.analysis.report import load_log
from drake_walk.builders.steered_walk import add_commanded_planner, step_limits
from drake_walk.runs.preflight import check_runnable
from drake_walk.runs.walk import run_walk
from drake_walk.cli import main
from drake_walk.common.errors import InputError
from drake_walk.gait import Side
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.scenario import Scenario, WalkCommand, load_scenario


def _run_main(argv, capfd):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as e:
        code = e.code
    return (code, *capfd.readouterr())


BAD_COMMANDS = {
    "nan speed": ("[{time: 1.0, forward: .nan}]", "walk.commands[0].forward = nan"),
    "infinite time": ("[{time: .inf, forward: 0.1}]", "walk.commands[0].time = inf"),
    "negative time": ("[{time: -1.0, forward: 0.1}]", "walk.commands[0].time = -1.0"),
    "out of order": ("[{time: 3.0, forward: 0.1}, {time: 1.0}]",
                     "walk.commands[1].time = 1.0: must be after walk.commands[0].time"),
    "repeated time": ("[{time: 1.0}, {time: 1.0, yaw_rate: 0.1}]",
                      "walk.commands[1].time = 1.0"),
    "unknown key": ("[{time: 1.0, speed: 0.1}]", "speed"),
}


@pytest.mark.parametrize("name", BAD_COMMANDS)
def test_bad_commands_are_refused_with_one_line(name, tmp_path, capfd):
    text, expected = BAD_COMMANDS[name]
    path = tmp_path / "bad.yaml"
    path.write_text(f"walk:\n  commands: {text}\n")
    code, out, err = _run_main(["walk", "--scenario", path, "--out", tmp_path / "out"],
                               capfd)
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err and expected in err, err
    assert not (tmp_path / "out").exists()


def test_the_bundled_tour_loads():
    scenario = load_scenario(scenarios_dir() / "steered_tour.yaml")
    assert [c.time for c in scenario.walk.commands] == [1.0, 5.0, 9.0, 12.0, 15.0]
    assert scenario.walk.commands[3].forward == -0.1


def _planner_diagram(commands, final_standing_time=0.5):
    scenario = Scenario()
    scenario.walk.commands = [WalkCommand(*row) for row in commands]
    scenario.walk.final_standing_time = final_standing_time
    builder = DiagramBuilder()
    commanded = add_commanded_planner(builder, scenario)
    ports = {}
    for name in ("com_desired", "com_velocity_desired", "zmp_desired", "support_phase",
                 "left_sole_pose_desired", "walk_command_applied", "committed_footstep",
                 "replan_status", "body_orientation_desired"):
        ports[name] = builder.ExportOutput(commanded.planner.GetOutputPort(name), name)
    diagram = builder.Build()
    return diagram, commanded, scenario


def _sample(diagram, simulator, times):
    """The diagram's outputs at each time (advancing the simulator)."""
    context = simulator.get_context()
    rows = []
    for t in times:
        simulator.AdvanceTo(t)
        rows.append({name: (diagram.GetOutputPort(name).Eval(context))
                     for name in ("com_desired", "com_velocity_desired", "support_phase",
                                  "walk_command_applied", "committed_footstep",
                                  "replan_status", "body_orientation_desired")})
    return rows


def test_planner_system_walks_turns_and_stops_on_its_ports():
    diagram, commanded, scenario = _planner_diagram(
        [(0.2, 0.2, 0.0, 0.0), (2.0, 0.2, 0.0, 0.3), (3.5, 0.0, 0.0, 0.0)])
    simulator = Simulator(diagram)
    times = np.arange(0.0, commanded.duration, 0.005)
    rows = _sample(diagram, simulator, times)
    com = np.array([r["com_desired"] for r in rows])
    velocity = np.array([r["com_velocity_desired"] for r in rows])
    # The planned CoM is continuous through every replan: tick to tick it moves by
    # |cdot| dt (< 0.3 m/s * 5 ms) and its velocity by |cddot| dt (< 2 m/s^2 * 5 ms).
    assert np.abs(np.diff(com[:, :2], axis=0)).max() < 0.3 * 0.005
    assert np.abs(np.diff(velocity[:, :2], axis=0)).max() < 2.0 * 0.005
    status = rows[-1]["replan_status"]
    assert status[0] >= 4 and status[1] == 0 and status[2] <= 1e-9
    # It turned (the heading follows the feet) and ended at rest.
    assert rows[-1]["body_orientation_desired"][2] > 0.2
    assert np.abs(velocity[-1]).max() < 1e-12
    assert set(np.unique([r["support_phase"][0] for r in rows])) == {0.0, 1.0, 2.0}


def test_planner_clips_commands_and_says_so(caplog):
    diagram, commanded, scenario = _planner_diagram([(0.0, 1.0, 0.0, -2.0), (1.0, 0, 0, 0)])
    simulator = Simulator(diagram)
    with caplog.at_level(logging.WARNING, logger="drake_walk"):
        simulator.AdvanceTo(0.1)
    applied = diagram.GetOutputPort("walk_command_applied").Eval(simulator.get_context())
    limits = step_limits(scenario)
    assert_allclose(applied, [limits.max_forward_step / 1.0, 0.0,
                              -limits.max_yaw_step / 1.0])
    assert any("clipped" in record.getMessage() for record in caplog.records)


def test_footsteps_ahead_can_be_changed_mid_walk_from_a_script():
    diagram, commanded, scenario = _planner_diagram([(0.2, 0.2, 0.0, 0.0)])
    simulator = Simulator(diagram)
    simulator.AdvanceTo(1.0)  # walking; the next liftoff is at 1.7 s (left foot)
    planner = commanded.planner
    context = planner.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    walk = planner.walk_state(context)
    swing = walk.piece.footsteps.steps[walk.piece.next_step].side
    with pytest.raises(InputError, match="lifts off next"):
        planner.set_footsteps_ahead(context, [(swing.other(), 0.3, 0.0, 0.0)])
    sign = 1.0 if swing == Side.LEFT else -1.0
    script = [(swing, 0.25, sign * 0.12, 0.1), (swing.other(), 0.25, -sign * 0.06, 0.1)]
    planner.set_footsteps_ahead(context, script)
    landed = []
    for t in np.arange(1.0, 4.0, 0.05):
        simulator.AdvanceTo(t)
        row = diagram.GetOutputPort("committed_footstep").Eval(simulator.get_context())
        if np.all(np.isfinite(row)) and (not landed or not np.array_equal(row, landed[-1])):
            landed.append(row.copy())
    # The two scripted landings, in order, then the command takes over again.
    poses = [tuple(np.round(r[:4], 12)) for r in landed]
    assert (float(swing), 0.25, sign * 0.12, 0.1) in poses
    k = poses.index((float(swing), 0.25, sign * 0.12, 0.1))
    assert poses[k + 1] == (float(swing.other()), 0.25, -sign * 0.06, 0.1)
    status = diagram.GetOutputPort("replan_status").Eval(simulator.get_context())
    assert status[1] == 0 and status[2] <= 1e-9


@pytest.fixture(scope="module")
def short_commanded_walk(tmp_path_factory):
    """Start, turn, stop, in closed loop (paper gains, contact simulation)."""
    scenario = Scenario()
    scenario.walk.commands = [WalkCommand(0.0, 0.2), WalkCommand(1.5, 0.2, 0.0, 0.3),
                              WalkCommand(2.5)]
    scenario.walk.final_standing_time = 0.5
    out = tmp_path_factory.mktemp("commanded") / "run"
    return out, run_walk(scenario, out, replay=False)


def test_short_commanded_walk_starts_turns_and_stops(short_commanded_walk):
    out, metrics = short_commanded_walk
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"] >= 3
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    assert max(metrics["com_rms_error_m"]) <= 0.01
    assert metrics["replans_refused"] == 0 and metrics["replan_max_com_jump"] <= 1e-9
    assert metrics["steps_after_stop"] <= 2
    assert metrics["body_center_path_max_distance_to_command_m"] <= 0.10
    log = load_log(out)
    assert log["reference_pose"][-1, 2] > 0.2  # it turned
    on_disk = json.loads((out / "metrics.json").read_text())
    assert on_disk["steps_after_stop"] == metrics["steps_after_stop"]


@pytest.mark.slow
def test_the_tour_meets_the_issue_targets(tmp_path):
    scenario = load_scenario(scenarios_dir() / "steered_tour.yaml")
    scenario.walk.final_standing_time = 3.0  # stand a while after the stop
    metrics = run_walk(scenario, tmp_path / "tour", replay=False)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"] >= 14
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    assert max(metrics["com_rms_error_m"]) <= 0.01
    assert metrics["body_center_path_max_distance_to_command_m"] <= 0.10
    assert metrics["replans_refused"] == 0 and metrics["replan_max_com_jump"] <= 1e-9
    assert metrics["command_clipped_fraction"] == 0.0
    assert metrics["steps_after_stop"] <= 2
    assert metrics["rest_window_s"] >= 3.0
    assert metrics["com_speed_at_rest_max_m_s"] < 1e-3


@pytest.mark.slow
def test_commands_beyond_the_limits_are_clipped_and_never_a_fall(tmp_path):
    scenario = Scenario()
    scenario.walk.commands = [WalkCommand(0.5, 0.6, 0.2, 0.0), WalkCommand(3.0, -0.5, 0.0,
                                                                            1.0),
                              WalkCommand(6.0)]
    metrics = run_walk(scenario, tmp_path / "clipped", replay=False)
    assert not metrics["fell"]
    assert metrics["command_clipped_fraction"] > 0.3
    # Forward: 0.6 -> 0.22 and -0.5 -> -0.11 m/s; yaw rate 1.0 -> 0.42 rad/s.
    assert metrics["command_max_clipping"][0] == pytest.approx(0.39)
    assert metrics["command_max_clipping"][2] == pytest.approx(1.0 - 0.4248, abs=1e-3)
    assert metrics["steps_completed"] == metrics["steps_planned"]
    assert math.isfinite(metrics["com_speed_at_rest_max_m_s"])


def test_a_steered_walk_climbs_and_turns_on_a_known_ramp(tmp_path):
    """The online planner on known terrain, in closed loop: every landing put on the
    ramp, every replan accepted with its height, the CoM up with the feet."""
    scenario = load_scenario(scenarios_dir() / "steered_ramp.yaml")
    metrics = run_walk(scenario, tmp_path / "ramp", replay=False)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"] >= 12
    assert metrics["replans_refused"] == 0 and metrics["replan_max_com_jump"] <= 1e-9
    assert max(metrics["zmp_rms_error_m"]) <= 0.015
    assert metrics["zmp_inside_support_fraction"] >= 0.99
    log = load_log(tmp_path / "ramp")
    assert log["reference_pose"][-1, 2] > 0.3  # it turned on the ramp
    ramp = scenario.ground.ramps[0]
    slope = math.tan(math.radians(ramp.angle_degrees))
    final_x = log["footsteps"][-2:, 1].mean()
    rise = slope * (final_x - ramp.start)
    assert rise > 0.06  # well up the ramp
    com = log["com_desired"][-1, 2]
    assert com == pytest.approx(scenario.gait.com_height + rise, abs=0.01)
    assert log["com_estimated"][-1, 2] == pytest.approx(com, abs=0.01)


def test_scripted_commands_the_terrain_would_stop_are_refused_before_the_run(tmp_path,
                                                                           capfd):
    """A landing the known terrain refuses (a swing too low for the riser) would leave
    the scripted walk standing in front of the stairs: refused before simulating."""
    path = tmp_path / "stuck.yaml"
    path.write_text("walk:\n  step_height: 0.02\n  commands: [{time: 1.0, forward: 0.2},"
                    " {time: 6.0}]\nground:\n  stairs: [{start: 1.0, rise: 0.06, run: 0.25,"
                    " count: 2}]\n")
    code, out, err = _run_main(["walk", "--scenario", path, "--out", tmp_path / "out"],
                               capfd)
    assert code == 2, err
    line = [text for text in err.splitlines() if "error" in text]
    assert len(line) == 1 and "Traceback" not in err, err
    assert "walk.commands: at t = " in line[0] and "step_height = 0.02" in line[0]
    assert not (tmp_path / "out").exists()
    # With a swing high enough the same commands climb: no refusal.
    path.write_text(path.read_text().replace("0.02", "0.05"))
    check_runnable(load_scenario(path), "walk")
