"""Config: every dataclass a run reads from YAML, and the bundled scenario and campaign
files beside them (`scenarios/`, `campaigns/`).

- `scenario`: `Scenario` (a whole run: gait, controller, walk, planner, robot, resolver,
  dance, periods, plant, simulator, perturbations) with its sections
  (`ControllerConfig`, `PlannerConfig`, `WalkConfig`, `PushConfig`, `WalkCommand`,
  `FootstepRow`, `RobotConfig`), `default_scenario` and `load_scenario`.
- `perturbations`: the simulated world's departures from the nominal one
  (`ModelErrorConfig`, `SensorConfig`, `GroundConfig`).
- `dance`: `DanceConfig`, the dance section.
- `arm_motion`: `ArmMotionConfig` (walk.arm_motion: waves, hand tasks, arm swing
  while walking) with `HandPoseTask` and `ArmSwingConfig`.
- `drake_checks`: Drake's own configs (`MultibodyPlantConfig`, `SimulatorConfig`)
  checked before Drake sees them.
- `limits`: bounds shared by the command line and the scenario (`MAX_STEPS`).

The gait's and resolver's parameters (`drake_walk.gait.GaitParameters`,
`drake_walk.kinematics.ResolverGains`) and the robot description
(`drake_walk.robots.RobotDescription`) are dataclasses of their own layers that a
scenario holds. The checked YAML reader they all go through is
`drake_walk.common.yaml_files`, below every layer (robot descriptions use it too).
"""

from drake_walk.config.arm_motion import ArmMotionConfig, ArmSwingConfig, HandPoseTask
from drake_walk.config.dance import DanceConfig
from drake_walk.config.perturbations import GroundConfig, ModelErrorConfig, SensorConfig
from drake_walk.config.scenario import (
    ControllerConfig,
    FootstepRow,
    PlannerConfig,
    PushConfig,
    RobotConfig,
    Scenario,
    WalkCommand,
    WalkConfig,
    default_scenario,
    load_scenario,
)

__all__ = [
    "ArmMotionConfig", "ArmSwingConfig", "HandPoseTask", "DanceConfig", "GroundConfig", "ModelErrorConfig", "SensorConfig",
    "ControllerConfig", "FootstepRow", "PlannerConfig", "PushConfig", "RobotConfig",
    "Scenario", "WalkCommand", "WalkConfig", "default_scenario", "load_scenario",
]
