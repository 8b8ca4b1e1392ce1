"""The walking diagram steered live from a Meshcat browser (`drake-walk steer`)."""

import copy
from drake_walk.config.scenario import Scenario
from drake_walk.builders.steered_walk import step_limits
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.systems.meshcat_walk_command import MeshcatWalkCommand


def build_steer_diagram(scenario: Scenario, meshcat, stepped: bool = False):
    """The walking diagram steered from `meshcat` (with `stepped`, its two parts
    apart: build_walk_diagram); returns (WalkDiagram, command)."""
    scenario = copy.deepcopy(scenario)
    scenario.walk.commands = []  # the sliders steer
    bounds = step_limits(scenario).command_bounds(scenario.gait.step_period)
    holder = {}

    def source(builder):
        holder["command"] = builder.AddNamedSystem(
            "meshcat_walk_command", MeshcatWalkCommand(meshcat, bounds))
        return holder["command"].get_output_port()

    walk = build_walk_diagram(scenario, meshcat=meshcat, walk_command_source=source,
                              stepped=stepped)
    return walk, holder["command"]


