"""The robots drake-walk knows: bundled descriptions by name, or a user's YAML file.

A bundled robot is a folder of the repository's models/ (the `drake_walk_models`
package) holding a `robot.yaml`; a user's robot is any description file. Relative paths
in a description (its model file, its packages' folders) are relative to the file.
"""

from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from drake_walk.common.errors import InputError
from drake_walk.common.paths import models_dir
from drake_walk.robots.description import RobotDescription
from drake_walk.common.yaml_files import load_yaml_file

DEFAULT_ROBOT = "humanoid"
DESCRIPTION_FILE_NAME = "robot.yaml"


def bundled_robots() -> dict[str, Path]:
    """The bundled robots: name -> description file."""
    return {path.parent.name: path
            for path in sorted(models_dir().glob(f"*/{DESCRIPTION_FILE_NAME}"))}


def description_file(robot: str) -> Path:
    """The description file of a bundled robot's name, or of a path to a YAML file."""
    bundled = bundled_robots()
    if robot in bundled:
        return bundled[robot]
    if robot.endswith((".yaml", ".yml")):
        return Path(robot)
    raise InputError(f"robot '{robot}' is neither a bundled robot "
                     f"({', '.join(bundled)}) nor a description file (.yaml)")


def load_robot_description(robot: str = DEFAULT_ROBOT) -> RobotDescription:
    """The description of a bundled robot (by name) or of a description file, checked;
    relative paths in it made absolute."""
    path = description_file(robot)
    description = load_yaml_file(path, RobotDescription, "robot description")
    folder = path.resolve().parent
    if description.model and "://" not in description.model:
        description.model = str(folder / description.model)
    for package in description.packages:
        if package.folder:  # (a distribution's path is inside the distribution)
            package.folder = str(folder / Path(package.folder).expanduser())
    description.validate()
    return description


def description_yaml(description: RobotDescription) -> str:
    """The description as YAML text (what a run's log records of its robot)."""
    return yaml_dump_typed(description)


def description_from_yaml(text: str) -> RobotDescription:
    """A description from description_yaml's text (as recorded), checked."""
    description = yaml_load_typed(schema=RobotDescription, data=text)
    description.validate()
    return description
