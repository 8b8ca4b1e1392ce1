"""Builders: the diagrams of the project, each built from a scenario in one function.

- `walk`: `build_walk_diagram`, the paper's Fig. 4 closed around the simulated robot
  (`WalkDiagram` holds the handles a caller needs).
- `dance`: `build_dance_diagram`, the arms dance while the legs keep the CoM.
- `steered_walk`: the commanded footstep planner that stands in for the fixed-plan
  planners when a walk is steered (`walk.commands`); `steer`: `build_steer_diagram`,
  the walk steered from Meshcat sliders.
- `plan_diagram`: `build_planning_diagram`, the planners alone with loggers.
- `iss`: `build_iss_diagram` and `simulate_iss`, the walking controller around the
  rolling-sphere model of Sec. V.
- `simulation`: loggers, `simulate`, the Meshcat replay and graph export.
- `fall_monitor`: the simulator monitor that ends a run whose robot fell.

The runs that write output folders are drake_walk.runs.
"""

from drake_walk.builders.dance import DanceDiagram, build_dance_diagram
from drake_walk.builders.plan_diagram import build_planning_diagram
from drake_walk.builders.simulation import SimulationRun, simulate
from drake_walk.builders.walk import WalkDiagram, build_walk_diagram

__all__ = ["DanceDiagram", "build_dance_diagram", "build_planning_diagram",
           "SimulationRun", "simulate", "WalkDiagram", "build_walk_diagram"]
