"""`drake-walk walk`: the walk simulated, its log, metrics, plots, replay and graph
written (the diagram is drake_walk.builders.walk)."""

import copy
import shutil
import numpy as np
from pydrake.geometry import StartMeshcat
from drake_walk.analysis import save_log, true_com, write_report
from drake_walk.builders.arm_motion import arm_motion_log
from drake_walk.builders.fall_monitor import fall_monitor
from drake_walk.builders.steered_walk import commanded_log
from drake_walk.builders.walk import WalkDiagram, build_walk_diagram
from drake_walk.builders.simulation import (
    actuation_log,
    scenario_text,
    simulate,
    write_diagram_graph,
    write_replay,
)
from drake_walk.gait import (
    footstep_array,
)
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.robots import description_yaml
from drake_walk.config.scenario import Scenario


def walk_log(walk: WalkDiagram, run, scenario: Scenario, feedforward_only: bool) -> dict:
    """log.npz's arrays for a walk run (the CoM from the plant's true state)."""
    plant = walk.plant
    nq = plant.num_positions()
    state = run.signals["plant_state"]
    return dict(
        kind=np.array("walk"), feedforward_only=np.array(feedforward_only),
        t=run.times, q=state[:, :nq], v=state[:, nq:],
        position_names=np.array(plant.GetPositionNames(add_model_instance_prefix=False)),
        com_desired=run.signals["com_desired"], com_measured=true_com(state[:, :nq], walk.robot.description),
        com_estimated=run.signals["com_estimated"],
        zmp_desired=run.signals["zmp_desired"], zmp_measured=run.signals["zmp_measured"],
        zmp_desired_step_start=run.signals["zmp_desired_step_start"],
        foot_normal_forces=run.signals["foot_normal_forces"],
        support=run.signals["support"], non_sole_contacts=run.signals["non_sole_contacts"],
        resolver_damping=run.signals["resolver_damping"],
        **actuation_log(walk.sim, run),
        **arm_motion_log(scenario, walk.robot, run),
        footsteps=footstep_array(walk.footsteps),
        touchdown_times=np.array([step.touchdown_time for step in walk.footsteps.steps]),
        planned_duration_s=np.array(walk.duration),
        model_file=np.array(walk.robot.model_file),
        robot_yaml=np.array(description_yaml(walk.robot.description)),
        scenario_yaml=np.array(scenario_text(scenario)),
        sim_time_s=np.array(run.sim_time_s), wall_time_s=np.array(run.wall_time_s))


def run_walk(scenario: Scenario, out_dir, steps: int | None = None,
             feedforward_only: bool = False, replay: bool = True) -> dict:
    """Simulates the walk; writes log.npz, metrics.json, plots, replay.html and the
    diagram's graph into out_dir. Returns the metrics."""
    scenario = copy.deepcopy(scenario)  # the caller's stays as it was
    if steps is not None:
        scenario.walk.steps = steps
    meshcat = StartMeshcat() if replay else None
    walk = build_walk_diagram(scenario, feedforward_only=feedforward_only,
                              meshcat=meshcat, stepped=True)
    run = simulate(walk.diagram, walk.plant, walk.initial_q, walk.duration, scenario,
                   walk.loggers, meshcat=meshcat, monitor=fall_monitor(walk),
                   setup=walk.setup)
    log = walk_log(walk, run, scenario, feedforward_only)
    if walk.commanded is not None:
        log.update(commanded_log(run, walk.footsteps))
    with atomic_output_dir(out_dir) as staging:
        save_log(staging, log)
        metrics = write_report(log, staging)
        if meshcat is not None:
            write_replay(meshcat, staging / "replay.html")
        dot_source = walk.diagram.GetGraphvizString(max_depth=1)
        (staging / "diagram.dot").write_text(dot_source)
        if shutil.which("dot"):
            write_diagram_graph(walk.diagram, staging, "diagram")
    return metrics


def walk_summary(metrics: dict, out_dir) -> str:
    """The one line `drake-walk walk` prints of a finished walk."""
    zmp = ", ".join(f"{100 * e:.2f}" for e in metrics["zmp_rms_error_m"])
    com = ", ".join(f"{100 * e:.2f}" for e in metrics["com_rms_error_m"])
    return (f"walk: {metrics['steps_completed']}/{metrics['steps_planned']} steps, "
            f"{'FELL' if metrics['fell'] else 'no fall'}; ZMP RMS error (x, y) [{zmp}] cm, "
            f"CoM [{com}] cm; {metrics['real_time_factor']:.2f}x real time; "
            f"wrote {out_dir}")
