"""Runs: one function per command, each writing its output folder whole or not at all.

- `walk`: `run_walk` (`drake-walk walk`); `dance`: `run_dance`; `steer`: `run_steer`;
  `plan`: `write_plan`; `diagrams`: `write_all_diagrams`; `report`: `report_folder`;
  `robots`: `robots_table` (`drake-walk robots`).
- `preflight`: `check_runnable`, everything a run will need checked before it starts.
- `output_folder`: `atomic_output_dir`, `check_output_dir`: an output folder is either
  written completely or left as it was.
"""

from drake_walk.runs.dance import run_dance
from drake_walk.runs.diagrams import write_all_diagrams
from drake_walk.runs.plan import write_plan
from drake_walk.runs.preflight import check_runnable
from drake_walk.runs.report import report_folder
from drake_walk.runs.steer import run_steer
from drake_walk.runs.walk import run_walk

__all__ = ["run_dance", "write_all_diagrams", "write_plan", "check_runnable",
           "report_folder", "run_steer", "run_walk"]
