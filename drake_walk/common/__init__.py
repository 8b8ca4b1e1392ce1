"""Common: what every layer may use, depending on nothing else of the package.

- `errors`: `InputError` (bad input: exit status 2, one line), `SimulationFailed`,
  `require`.
- `yaml_files`: checked YAML reading that names the field at fault (unknown keys,
  types, duplicate keys, sizes), for scenarios, campaigns and robot descriptions.
- `paths`: where the package's data lies (`models_dir`, `scenarios_dir`,
  `campaigns_dir`).
"""

from drake_walk.common.errors import InputError, SimulationFailed, require

__all__ = ["InputError", "SimulationFailed", "require"]
