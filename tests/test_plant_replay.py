"""The bench's "plant alone, replaying the walk" (drake_walk.studies.bench.plant_replay) repeats
the walk: the same plant fed, by C++ TrajectorySources, the servo command and
feed-forward torques recorded at every plant step of a walking diagram's run.

Over a short walk through its first lift-off and touchdown (contacts change), the
replayed floating base stays within 1e-9 m of the walk's at every plant step (the same
arithmetic on the same inputs: round-off at most) and the plant sees the same servo
command; a replay that drops the feed-forward torques does not reproduce the walk, so
the check can tell.
"""

import dataclasses

import numpy as np
import pytest

from drake_walk.builders.walk import build_walk_diagram
from drake_walk.studies.bench.plant_replay import (
    build_plant_replay,
    record_plant_inputs,
    replay_deviation,
)
from drake_walk.config.scenario import Scenario

REPLAY_TOLERANCE = 1e-9  # [m], as drake_walk.studies.bench.simulation.REPLAY_TOLERANCE
# [s] through the first single support (from 1.5 s) and the first touchdown (2.3 s)
# of a 2-step walk.
DURATION = 2.5


@pytest.fixture(scope="module")
def recorded():
    scenario = Scenario()
    walk = build_walk_diagram(scenario, steps=2)
    recording = record_plant_inputs(walk.diagram, walk.plant, walk.initial_q, DURATION,
                                    scenario)
    return scenario, walk, recording


def test_the_recording_holds_every_plant_step(recorded):
    scenario, walk, recording = recorded
    step = scenario.plant.time_step
    steps = round(DURATION / step) + 1
    assert len(recording.times) == steps
    np.testing.assert_allclose(recording.times, step * np.arange(steps), atol=1e-12)
    n = len(walk.sim.actuated_v_indices())
    assert recording.desired_state.shape == (steps, 2 * n)
    assert scenario.robot.servo_feedforward
    assert recording.actuation.shape == (steps, n)
    # The servo command moves every plant step once the walk moves (the hold).
    moving = np.abs(np.diff(recording.desired_state[-500:, :n], axis=0)).max(axis=1)
    assert np.all(moving > 0)
    # The walk did move: the body center shifted sideways over the support foot.
    sideways = np.ptp(recording.base_positions[:, 1])
    assert sideways > 0.01


def test_the_replay_reproduces_the_walk(recorded):
    scenario, walk, recording = recorded
    check = replay_deviation(scenario, recording, walk.initial_q)
    assert check["plant_steps"] == len(recording.times)
    assert check["max_base_position_deviation_m"] <= REPLAY_TOLERANCE
    assert check["max_servo_command_difference"] <= 1e-12
    assert abs(check["replay_height_change_m"]) < 0.02  # no fall
    assert check["replay_height_change_m"] == pytest.approx(
        check["walk_height_change_m"], abs=REPLAY_TOLERANCE)


def test_a_replay_without_the_feedforward_is_not_the_walk(recorded):
    scenario, walk, recording = recorded
    without = dataclasses.replace(recording, actuation=None)
    replay = build_plant_replay(scenario, without)
    check = replay_deviation(scenario, without, walk.initial_q, replay)
    assert check["max_base_position_deviation_m"] > 1e3 * REPLAY_TOLERANCE
