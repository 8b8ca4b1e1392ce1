"""Exporting the graphs of the project's diagrams: `drake-walk diagrams`."""

import shutil
from pathlib import Path

from drake_walk.builders.steered_walk import steered_scenario
from drake_walk.builders.dance import build_dance_diagram
from drake_walk.builders.iss import build_iss_diagram
from drake_walk.builders.plan_diagram import build_planning_diagram
from drake_walk.builders.simulation import write_diagram_graph
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.common.errors import InputError
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.config.scenario import Scenario


def project_diagrams(scenario: Scenario) -> dict:
    """Every diagram the project builds, by file name."""
    gains = scenario.controller
    return {
        "gait_planning": build_planning_diagram(scenario)[0],
        "walk": build_walk_diagram(scenario).diagram,
        "walk_feedforward_only": build_walk_diagram(
            scenario, feedforward_only=True).diagram,
        "walk_steered": build_walk_diagram(steered_scenario(scenario)).diagram,
        "dance": build_dance_diagram(scenario).diagram,
        "dance_without_compensation": build_dance_diagram(
            scenario, compensate=False).diagram,
        "iss_x": build_iss_diagram(gains.k_p[0], gains.k_c[0], axis="x",
                                   gait=scenario.gait)[0],
    }


def write_all_diagrams(scenario: Scenario, out_dir: str | Path) -> list[str]:
    """Writes a .dot and an .svg for each of `project_diagrams`; returns their names."""
    if shutil.which("dot") is None:
        raise InputError("Graphviz's 'dot' is not on PATH: install graphviz "
                         "(e.g. apt-get install graphviz) to render the SVG graphs")
    diagrams = project_diagrams(scenario)
    with atomic_output_dir(out_dir) as staging:
        for name, diagram in diagrams.items():
            # Two levels: the controller and robot subdiagrams with their blocks inside.
            write_diagram_graph(diagram, staging, name, max_depth=2)
    return sorted(diagrams)
