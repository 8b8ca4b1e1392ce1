"""drake-walk: humanoid walking and dancing with the CoM Jacobian with embedded motion.

Choi, Kim and You, "On the Walking Control for Humanoid Robot based on the Kinematic
Resolution of CoM Jacobian with Embedded Motion", built on Drake's systems framework.

The common case needs nothing deeper than this module::

    import drake_walk as dw

    scenario = dw.load_scenario(robot="g1")        # the robot's defaults, checked
    metrics = dw.run_walk(scenario, "runs/g1")     # simulate, write log, plots, replay
    print(metrics["zmp_rms_error_m"])

- Scenarios: `Scenario`, `load_scenario`, `default_scenario`, `WalkCommand`
  (drake_walk.config).
- Robots: `bundled_robots`, `load_robot_description` (drake_walk.robots).
- Plans: `make_gait_plan` (drake_walk.planning).
- Diagrams: `build_walk_diagram`, `build_dance_diagram`, `simulate`
  (drake_walk.builders).
- Runs that write an output folder: `run_walk`, `run_dance`, `run_steer`, `write_plan`
  (drake_walk.runs).
- Logs: `load_log`, `compute_metrics` (drake_walk.analysis).
- `InputError`: what every refusal of bad input raises.

The names load on first use, so `import drake_walk` (and the command line) stays fast.
"""

import importlib

__version__ = "0.1.0"

_HOMES = {
    "Scenario": "drake_walk.config.scenario",
    "load_scenario": "drake_walk.config.scenario",
    "default_scenario": "drake_walk.config.scenario",
    "bundled_robots": "drake_walk.robots",
    "load_robot_description": "drake_walk.robots",
    "make_gait_plan": "drake_walk.planning.gait_plan",
    "build_walk_diagram": "drake_walk.builders.walk",
    "build_dance_diagram": "drake_walk.builders.dance",
    "simulate": "drake_walk.builders.simulation",
    "run_walk": "drake_walk.runs.walk",
    "run_dance": "drake_walk.runs.dance",
    "run_steer": "drake_walk.runs.steer",
    "write_plan": "drake_walk.runs.plan",
    "load_log": "drake_walk.analysis.report",
    "compute_metrics": "drake_walk.analysis.report",
    "InputError": "drake_walk.common.errors",
    "WalkCommand": "drake_walk.config.scenario",
}

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name not in _HOMES:
        raise AttributeError(f"module 'drake_walk' has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value  # later lookups skip this function
    return value


def __dir__():
    return sorted(list(globals()) + __all__)
