"""Analysis: metrics, reports and plots from the logs a run records.

- `report`: log.npz in and out (`save_log`, `load_log`), `compute_metrics`,
  `write_report` (metrics.json and the plots),
  `true_com` (the CoM of the true state).
- `walk_metrics`: a walk's figures (ZMP and CoM errors, support polygon, footsteps
  landed, falls) and its plots.
- `plots`: figures like the paper's (Fig. 3, 7) and top views.
- `arm_metrics`: a walk with arm motion's figures (the support sole's free moment and
  yaw slip, the hands' errors) and the free-moment plot.
"""

from drake_walk.analysis.plots import plot_top_view, plot_zmp_com_against_time
from drake_walk.analysis.report import (
    compute_metrics,
    load_log,
    log_robot,
    save_log,
    true_com,
    write_report,
)
from drake_walk.analysis.walk_metrics import walk_metrics, zmp_inside_support_polygon

__all__ = [
    "plot_top_view", "plot_zmp_com_against_time", "compute_metrics", "load_log",
    "log_robot", "save_log", "true_com", "write_report",
    "walk_metrics", "zmp_inside_support_polygon",
]
