"""A walk steered by commands: the commanded footstep planner in the walking diagram.

`build_walk_diagram` calls `add_commanded_planner` when the scenario has
`walk.commands` (or a caller gives a command source, as `drake-walk steer` does); the
planner's outputs replace the fixed-plan planners' and the rest of the diagram is the
same. `commanded_log` adds what the planner did to log.npz.
"""

import copy
import logging
from dataclasses import dataclass

import numpy as np

from drake_walk.gait import FootstepPlan, ZmpComPlan
from drake_walk.planning.gait_plan import STOP_PERIODS, online_known_terrain, step_limits
from drake_walk.config.scenario import Scenario, WalkCommand
from drake_walk.systems.commanded_footstep_planner import CommandedFootstepPlanner
from drake_walk.systems.scripted_walk_command import ScriptedWalkCommand

_log = logging.getLogger("drake_walk")



@dataclass
class CommandedPlanner:
    planner: CommandedFootstepPlanner
    command_port: object  # the walk_command output port feeding the planner
    footsteps: FootstepPlan  # standing at the start
    plan: ZmpComPlan
    duration: float  # of a scripted run [s] (steer runs choose their own)

    def log_ports(self) -> dict:
        planner = self.planner
        ports = {"walk_command": self.command_port}
        for name in ("walk_command_applied", "reference_pose", "committed_footstep",
                     "replan_status"):
            ports[name] = planner.GetOutputPort(name)
        return ports


def commands_duration(scenario: Scenario) -> float:
    """How long a scripted run lasts [s]."""
    walk = scenario.walk
    last = walk.commands[-1].time if walk.commands else 0.0
    return last + STOP_PERIODS * scenario.gait.step_period + walk.final_standing_time


def steered_scenario(scenario: Scenario) -> Scenario:
    """The scenario steered by commands: its own walk.commands, or walking ahead at the
    paper's speed (2B / T) from t = 0 (e.g. to draw the steered diagram)."""
    steered = copy.deepcopy(scenario)
    if not steered.walk.commands:
        gait = steered.gait
        steered.walk.commands = [WalkCommand(
            0.0, 2 * gait.half_step_length / gait.step_period)]
    return steered


def add_commanded_planner(builder, scenario: Scenario,
                          walk_command_source=None) -> CommandedPlanner:
    """The commanded footstep planner, fed by the scenario's walk.commands or, if given,
    by walk_command_source(builder) (an output port of 3: forward, lateral, yaw rate)."""
    gait, walk = scenario.gait, scenario.walk
    limits = step_limits(scenario)
    planner = builder.AddNamedSystem("commanded_footstep_planner", CommandedFootstepPlanner(
        gait, limits, scenario.control_period, walk.step_height,
        final_standing_time=walk.final_standing_time,
        terrain=online_known_terrain(scenario)))
    if walk_command_source is None:
        rows = [(c.time, c.forward, c.lateral, c.yaw_rate) for c in walk.commands]
        for i, row in enumerate(rows):
            clipped = limits.clip(row[1:], gait.step_period)
            if not np.array_equal(clipped, row[1:]):
                _log.warning("walk.commands[%d] (%s) will be clipped to the robot's "
                             "limits: (%s)", i, ", ".join(f"{v:g}" for v in row[1:]),
                             ", ".join(f"{v:g}" for v in clipped))
        source = builder.AddNamedSystem("walk_command", ScriptedWalkCommand(rows))
        port = source.get_output_port()
    else:
        port = walk_command_source(builder)
    builder.Connect(port, planner.GetInputPort("walk_command"))
    piece = planner.initial_state.piece
    return CommandedPlanner(planner, port, piece.footsteps, piece.plan,
                            commands_duration(scenario))


def commanded_log(run, footsteps: FootstepPlan) -> dict:
    """log.npz's arrays of a commanded walk: the landings decided while it walked (as
    `footsteps` and `touchdown_times`, replacing the fixed plan's) and the commands."""
    committed = run.signals["committed_footstep"]
    rows, touchdowns = [], []
    previous = None
    for row in committed:
        if not np.all(np.isfinite(row)):
            continue
        if previous is None or not np.array_equal(row, previous):
            rows.append(row[:4])
            touchdowns.append(row[4])
        previous = row
    initial = [(0.0, *footsteps.initial_left), (1.0, *footsteps.initial_right)]
    return dict(
        footsteps=np.array(initial + [tuple(r) for r in rows], dtype=float).reshape(-1, 4),
        touchdown_times=np.array(touchdowns, dtype=float),
        liftoff_times=np.array(touchdowns, dtype=float) - (
            footsteps.step_period - 2 * footsteps.double_support_change_time),
        walk_command=run.signals["walk_command"],
        walk_command_applied=run.signals["walk_command_applied"],
        reference_pose=run.signals["reference_pose"],
        replan_status=run.signals["replan_status"])




