"""Apps: the diagram builders and the runs of `drake-walk`.

- `walk`: `build_walk_diagram` (the paper's Fig. 4 around the simulated robot) and
  `run_walk`.
- `dance`: `build_dance_diagram` (arms dance, legs keep the CoM) and `run_dance`.
- `iss`: the input-to-state stability study of Sec. V (`run_iss`, `run_iss_map`).
- `plan`: `write_plan` and `build_planning_diagram` (`drake-walk plan`).
- `planning`: `make_gait_plan`, a scenario's footsteps and their ZMP/CoM plan.
- `multibody_plan`: the multibody ZMP of a gait plan (the resolver fed the plan) and
  the plan compensated for it (`multibody_zmp_of_plan`, `compensated_plan`).
- `diagrams`: `write_all_diagrams` (`drake-walk diagrams`).
- `simulation`: loggers, `simulate`, the Meshcat replay and graph export.
- `commanded_walk`: the commanded footstep planner in the walking diagram (walks
  steered by `walk.commands`); `steer`: `run_steer` (`drake-walk steer`, live Meshcat).
"""

from drake_walk.apps.dance import build_dance_diagram, run_dance
from drake_walk.apps.walk import build_walk_diagram, run_walk

__all__ = ["build_dance_diagram", "run_dance", "build_walk_diagram", "run_walk"]
