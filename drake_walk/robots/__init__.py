"""Robots: what a robot is to drake-walk, and loading one into a MultibodyPlant.

The only package that knows a particular robot: every body, joint, frame or limb name
comes from a robot description (a YAML file, `models/<name>/robot.yaml` for the bundled
ones), and the rest of drake-walk asks the `Robot` handles for them.

Public API:
- `RobotDescription` (and its parts `LegDescription`, `ArmDescription`,
  `SoleDescription`, `FrameDescription`, `PackageDescription`, `ServoGains`): the
  description schema.
- `load_robot_description(name_or_file)`, `bundled_robots()`, `DEFAULT_ROBOT`;
  `description_yaml` / `description_from_yaml`: a description as a run log keeps it.
- `Robot`, `Limb`, `SoleSize`: handles on a robot inside a finalized plant.
- `add_robot(plant, description)`, `finalize(plant, description)` (Drake's refusal of
  the model as an InputError), `make_robot(plant, instance, description)`,
  `make_robot_plant(description)`: loading (through `model_loading`: real models'
  meshes converted, mimic and inertia patched, actuators added);
  `apply_contact_filters(plant, scene_graph, robot)` after Finalize (soles with corner
  spheres, robots without self-collision).
- `nominal_posture(robot, com_height, half_step_width)`, `nominal_arm_positions(robot)`:
  the standing posture the runs start from.
- `checks.check_robot(description, gait)`: a description against its model (frames,
  ground, stance torques, joint limits, the resolver's conditioning), what `drake-walk
  robots check` prints and what `walk` and `dance` refuse; `drafting.draft(model)`: a
  description drafted from a URDF or SDF alone (`drake-walk robots new`).
"""

from drake_walk.robots.catalog import (
    DEFAULT_ROBOT,
    bundled_robots,
    description_file,
    description_from_yaml,
    description_yaml,
    load_robot_description,
)
from drake_walk.robots.description import (
    ArmDescription,
    FrameDescription,
    LegDescription,
    PackageDescription,
    RobotDescription,
    ServoGains,
    SoleDescription,
)
from drake_walk.robots.posture import nominal_arm_positions, nominal_posture
from drake_walk.robots.robot import (
    Limb,
    Robot,
    SoleSize,
    add_robot,
    finalize,
    apply_contact_filters,
    make_robot,
    make_robot_plant,
)

__all__ = [
    "DEFAULT_ROBOT", "bundled_robots", "description_file", "description_from_yaml",
    "description_yaml", "load_robot_description",
    "ArmDescription", "FrameDescription", "LegDescription", "PackageDescription",
    "RobotDescription", "ServoGains", "SoleDescription", "nominal_arm_positions", "nominal_posture",
    "Limb", "Robot", "SoleSize", "add_robot", "apply_contact_filters", "finalize", "make_robot", "make_robot_plant",
]
