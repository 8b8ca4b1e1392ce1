"""`drake-walk dance`: the dance simulated, its log, metrics, plots and replay written.

The diagram is drake_walk.builders.dance; this module runs it and measures the hand
task's errors on the true state when the scenario has one.
"""

import copy
import json
import numpy as np
from pydrake.geometry import StartMeshcat
from drake_walk.analysis import save_log, true_com, write_report
from drake_walk.builders.simulation import (
    actuation_log,
    scenario_text,
    simulate,
    write_replay,
)
from drake_walk.builders.dance import DanceDiagram, build_dance_diagram, hand_pose
from drake_walk.builders.fall_monitor import fall_monitor
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.robots import description_yaml
from drake_walk.config.scenario import Scenario




def hand_task_errors(built: DanceDiagram, times: np.ndarray, q: np.ndarray,
                     start_time: float) -> dict:
    """The hand task's position and orientation errors of the true state (the
    simulated robot's hand against the task), from the dance's start_time on."""
    desired, _ = built.hand_source.sample(times)
    nominal = hand_pose(built.model, built.initial_q, built.hand_arm).rotation()
    context = built.model.plant.CreateDefaultContext()
    frame = built.model.end_frame(built.model.arms[built.hand_arm].name)
    measured, angle = np.zeros_like(desired), np.zeros(len(times))
    for i, q_i in enumerate(q):
        built.model.plant.SetPositions(context, q_i)
        pose = frame.CalcPoseInWorld(context)
        measured[i] = pose.translation()
        angle[i] = nominal.inverse().multiply(pose.rotation()).ToAngleAxis().angle()
    error = np.linalg.norm(measured - desired, axis=1)
    dancing = times >= start_time
    return dict(hand_position_desired=desired, hand_position_measured=measured,
                metrics=dict(hand_task_arm=built.model.arms[built.hand_arm].name,
                             hand_position_error_max_m=float(error[dancing].max()),
                             hand_position_error_rms_m=float(np.sqrt(np.mean(
                                 error[dancing] ** 2))),
                             hand_orientation_error_max_rad=float(angle[dancing].max()),
                             hand_travel_m=float(np.ptp(desired, axis=0).max())))


def run_dance(scenario: Scenario, out_dir, duration: float | None = None,
              compensate: bool = True, replay: bool = True) -> dict:
    """Simulates the dance and writes log.npz, metrics.json, plots and replay.html.

    Returns the metrics. `duration` overrides scenario.dance.duration (the dance is
    squeezed into it: ramps and all).
    """
    scenario = copy.deepcopy(scenario)  # the caller's stays as it was
    if duration is not None:
        scenario.dance.duration = duration
        scenario.dance.ramp_time = min(scenario.dance.ramp_time, duration / 2)
        scenario.dance.validate()
    meshcat = StartMeshcat() if replay else None
    built = build_dance_diagram(scenario, compensate=compensate, meshcat=meshcat,
                                stepped=True)
    end_time = scenario.dance.start_time + scenario.dance.duration
    run = simulate(built.diagram, built.plant, built.initial_q, end_time, scenario,
                   built.loggers, meshcat=meshcat, monitor=fall_monitor(built))
    nq = built.plant.num_positions()
    state = run.signals["plant_state"]
    arm_q_indices = built.robot.arm_q_indices()
    position_names = np.array(built.plant.GetPositionNames(add_model_instance_prefix=False))
    log = dict(
        kind=np.array("dance"), compensation=np.array(compensate),
        dance_start_time=np.array(scenario.dance.start_time),
        planned_duration_s=np.array(end_time),
        t=run.times, q=state[:, :nq], v=state[:, nq:], position_names=position_names,
        com_desired=np.tile(built.com_desired, (len(run.times), 1)),
        com_measured=true_com(state[:, :nq], built.robot.description),
        zmp_measured=run.signals["zmp_measured"],
        arm_positions_desired=run.signals["arm_positions_desired"],
        **actuation_log(built.sim, run),
        arm_joint_names=position_names[arm_q_indices], arm_q_indices=arm_q_indices,
        model_file=np.array(built.robot.model_file),
        robot_yaml=np.array(description_yaml(built.robot.description)),
        scenario_yaml=np.array(scenario_text(scenario)),
        sim_time_s=np.array(run.sim_time_s), wall_time_s=np.array(run.wall_time_s))
    hand = None
    if built.hand_source is not None:
        hand = hand_task_errors(built, run.times, state[:, :nq], scenario.dance.start_time)
        log.update(hand_position_desired=hand["hand_position_desired"],
                   hand_position_measured=hand["hand_position_measured"])
    with atomic_output_dir(out_dir) as staging:
        save_log(staging, log)
        metrics = write_report(log, staging)
        if hand is not None:  # the hand task's figures join the report's
            metrics.update(hand["metrics"])
            (staging / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
        if meshcat is not None:
            write_replay(meshcat, staging / "replay.html")
    return metrics


def dance_summary(metrics: dict, out_dir) -> str:
    """The one line `drake-walk dance` prints of a finished dance."""
    return (f"dance: {'FELL; ' if metrics.get('fell') else ''}"
            f"CoM moved {1000 * metrics['com_max_horizontal_deviation_m']:.2f} mm, "
            f"ZMP {1000 * metrics['zmp_max_deviation_m']:.1f} mm; "
            f"{metrics['real_time_factor']:.2f}x real time; wrote {out_dir}")
