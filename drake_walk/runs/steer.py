"""`drake-walk steer`: walk the robot live from a Meshcat browser, at real-time rate.

The walking diagram of `drake-walk walk` with the commanded footstep planner fed by
Meshcat sliders (forward, lateral, yaw rate; arrow keys and A / D move them, Space
stops). With --duration the run ends by itself; otherwise it runs until Ctrl-C. With an
output folder it writes the same log, metrics, plots and replay as `walk`.
"""

import sys
import time

from pydrake.geometry import StartMeshcat

from drake_walk.analysis import save_log, write_report
from drake_walk.builders.steered_walk import commanded_log
from drake_walk.builders.simulation import collect_run, write_replay
from drake_walk.builders.fall_monitor import fall_monitor
from drake_walk.builders.steer import build_steer_diagram
from drake_walk.runs.walk import walk_log
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.builders.stepping import make_loop_simulator
from drake_walk.config.scenario import Scenario

# The simulator advances in slices this long, so Ctrl-C and the end of a --duration
# are honoured promptly.
SLICE = 0.1  # [s]




def run_steer(scenario: Scenario, out_dir=None, duration: float | None = None,
              meshcat=None, realtime_rate: float = 1.0, on_slice=None) -> dict | None:
    """Runs the steered walk (see the module docstring); returns the metrics if
    out_dir is given. on_slice(simulator, time), if given, is called after each slice
    (a test sets the sliders there)."""
    meshcat = meshcat if meshcat is not None else StartMeshcat()
    walk, command = build_steer_diagram(scenario, meshcat, stepped=True)
    # The robot and its controller stepped apart (drake_walk.builders.stepping): the
    # controller's Python runs once a control tick, and the simulator keeps the pace.
    simulator = make_loop_simulator(walk.diagram, walk.plant, walk.initial_q,
                                    scenario.simulator, scenario.ground)
    simulator.set_target_realtime_rate(realtime_rate)
    root = simulator.get_mutable_context()
    simulator.set_monitor(fall_monitor(walk))
    print(f"steer: open {meshcat.web_url()} ; arrows go and turn, A / D step sideways, "
          f"Space stops" + ("" if duration else "; Ctrl-C ends the run"), file=sys.stderr)
    meshcat.StartRecording()
    simulator.Initialize()
    start = time.perf_counter()
    fell = False
    try:
        while duration is None or root.get_time() < duration - 1e-9:
            target = root.get_time() + SLICE
            if duration is not None:
                target = min(target, duration)
            status = simulator.AdvanceTo(target)
            if status.reason() == status.ReturnReason.kReachedTerminationCondition:
                fell = True
                break
            if on_slice is not None:
                on_slice(simulator, root.get_time())
    except KeyboardInterrupt:
        pass
    wall = time.perf_counter() - start
    meshcat.StopRecording()
    command.remove_controls()
    if out_dir is None:
        return None
    meshcat.PublishRecording()
    run = collect_run(walk.loggers, root, wall, simulator)
    # The run lasted as long as asked (or until Ctrl-C): only a fall ends it early.
    walk.duration = duration if (fell and duration) else run.sim_time_s
    log = walk_log(walk, run, scenario, feedforward_only=False)
    log.update(commanded_log(run, walk.footsteps))
    with atomic_output_dir(out_dir) as staging:
        save_log(staging, log)
        metrics = write_report(log, staging)
        write_replay(meshcat, staging / "replay.html")
    return metrics


def steer_summary(metrics: dict, out_dir) -> str:
    """The one line `drake-walk steer` prints of a run that wrote a folder."""
    return (f"steer: {metrics['steps_completed']} steps, "
            f"{'FELL' if metrics['fell'] else 'no fall'}; "
            f"{metrics['sim_time_s']:.1f} s; wrote {out_dir}")
