"""The dance diagram (paper Sec. VI, first experiment): arms dance, legs keep the CoM.

Arm joint references (Fig. 5) enter the kinematic resolver as embedded joint-space
motions; both soles are held where they stand (the right leg is the base limb, the left
foot an embedded end-point motion at rest); a CoM regulator on the encoder estimate
commands the CoM velocity. The resolver's joint commands drive the plant's servos.
Without compensation the same arm motion is played with the legs held at the nominal
posture: the baseline that shows what the resolver buys.

With `dance.hand_task`, one arm's hand follows a world pose trajectory instead of its
waves (HandPoseSource): the resolver treats it as an end-point motion (Eq. 19 by the
damped pseudo-inverse of the 7-DOF arm, its joint references, held nominal, as the
null-space pull), and metrics.json gets the hand's errors measured on the true state.
Without compensation that arm stays at its nominal angles.
"""

import copy
import json
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import StartMeshcat
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_walk.analysis import save_log, true_com, write_report
from drake_walk.dance import ArmLayout
from drake_walk.common.errors import InputError
from drake_walk.apps.simulation import (
    actuation_log,
    add_loggers,
    add_replay_visualization,
    scenario_text,
    simulate,
    write_replay,
)
from drake_walk.apps.walk import fall_monitor
from drake_walk.output import atomic_output_dir
from drake_walk.plant import SimulatedRobot, add_servo_command_hold, add_simulated_robot
from drake_walk.robots import Robot, description_yaml, make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems import (
    ArmDanceSource,
    ComEstimator,
    ComRegulator,
    FixedLegsCommand,
    HandPoseSource,
    KinematicResolver,
    ZmpEstimator,
)


@dataclass
class DanceDiagram:
    diagram: object
    plant: object
    robot: Robot  # the simulated robot's handles
    sim: SimulatedRobot
    initial_q: np.ndarray
    com_desired: np.ndarray
    loggers: dict
    model: Robot | None = None  # the resolver's kinematic model
    hand_arm: int | None = None  # the hand task's arm (index into robot.arms)
    hand_source: object = None  # its HandPoseSource
    ground_tilt_degrees: tuple = (0.0, 0.0)  # the ground the fall monitor measures from


def build_dance_diagram(scenario: Scenario, compensate: bool = True,
                        meshcat=None) -> DanceDiagram:
    """The dance diagram; with `compensate` False, the legs stay at the nominal posture."""
    description = scenario.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, description, scenario.servo_gains(),
                              scenario.plant, scenario.ground)
    plant = sim.plant
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    arm_q_indices = model.arm_q_indices()
    hand_arm, layout = _hand_task_arm(scenario, model)
    dance = builder.AddNamedSystem("arm_dance", ArmDanceSource(
        scenario.dance, scenario.dance.waves_for(description.dance),
        layout, q0[arm_q_indices]))
    hand_source = None
    com_desired = np.array([0.0, 0.0, scenario.gait.com_height])

    if compensate:
        resolver = builder.AddNamedSystem("kinematic_resolver", KinematicResolver(
            model, q0, scenario.control_period, scenario.gait.com_height,
            initial_base=1, gains=scenario.resolver,
            actuated_v_indices=sim.actuated_v_indices(), hand_task_arm=hand_arm))
        if hand_arm is not None:
            hand_source = builder.AddNamedSystem("hand_pose_source", HandPoseSource(
                scenario.dance, scenario.dance.hand_task,
                _hand_pose(model, q0, hand_arm)))
            for port in ("hand_pose_desired", "hand_velocity_desired"):
                builder.Connect(hand_source.GetOutputPort(port),
                                resolver.GetInputPort(port))
        add_servo_command_hold(builder, sim, resolver, q0)
        for name, value in (("body_orientation_desired", np.zeros(3)),
                            ("left_sole_velocity_desired", np.zeros(6)),
                            ("right_sole_velocity_desired", np.zeros(6)),
                            ("support_phase", np.zeros(1))):
            source = builder.AddNamedSystem(name, ConstantVectorSource(value))
            builder.Connect(source.get_output_port(), resolver.GetInputPort(name))
        context = model.plant.CreateDefaultContext()
        model.plant.SetPositions(context, q0)
        for side, sole in zip(("left", "right"), model.sole_frames()):
            pose = sole.CalcPoseInWorld(context)
            source = builder.AddNamedSystem(
                f"{side}_sole_pose_desired", ConstantValueSource(AbstractValue.Make(pose)))
            builder.Connect(source.get_output_port(),
                            resolver.GetInputPort(f"{side}_sole_pose_desired"))
        for port in ("arm_positions_desired", "arm_velocities_desired"):
            builder.Connect(dance.GetOutputPort(port), resolver.GetInputPort(port))
        com_estimator = builder.AddNamedSystem("com_estimator", ComEstimator(
            model, plant.num_positions(), plant.num_velocities()))
        builder.Connect(plant.get_state_output_port(),
                        com_estimator.GetInputPort("plant_state"))
        builder.Connect(resolver.GetOutputPort("base_sole_pose"),
                        com_estimator.GetInputPort("base_sole_pose"))
        builder.Connect(resolver.GetOutputPort("base_limb"),
                        com_estimator.GetInputPort("base_limb"))
        regulator = builder.AddNamedSystem(
            "com_regulator", ComRegulator(scenario.dance.com_gain))
        target = builder.AddNamedSystem("com_desired", ConstantVectorSource(com_desired))
        builder.Connect(target.get_output_port(), regulator.GetInputPort("com_desired"))
        builder.Connect(com_estimator.GetOutputPort("com_measured"),
                        regulator.GetInputPort("com_measured"))
        builder.Connect(regulator.GetOutputPort("com_velocity_command"),
                        resolver.GetInputPort("com_velocity_command"))
    else:
        fixed = builder.AddNamedSystem("fixed_legs_command", FixedLegsCommand(
            q0, arm_q_indices, sim.actuated_v_indices(), plant.num_velocities()))
        for port in ("arm_positions_desired", "arm_velocities_desired"):
            builder.Connect(dance.GetOutputPort(port), fixed.GetInputPort(port))
        builder.Connect(fixed.GetOutputPort("servo_state_desired"),
                        sim.desired_state_input())

    zmp_estimator = builder.AddNamedSystem(
        "zmp_estimator", ZmpEstimator(plant, sim.robot.foot_body_names()))
    builder.Connect(plant.get_contact_results_output_port(),
                    zmp_estimator.GetInputPort("contact_results"))
    loggers = add_loggers(builder, scenario.log_period, {
        "plant_state": plant.get_state_output_port(),
        "zmp_measured": zmp_estimator.GetOutputPort("zmp_measured"),
        "arm_positions_desired": dance.GetOutputPort("arm_positions_desired"),
        "actuation": sim.net_actuation_output(),
    })
    add_replay_visualization(builder, meshcat)
    diagram = builder.Build()
    diagram.set_name("dance" if compensate else "dance_without_compensation")
    return DanceDiagram(diagram=diagram, plant=plant, robot=sim.robot, sim=sim,
                        initial_q=q0, com_desired=com_desired, loggers=loggers,
                        model=model, hand_arm=hand_arm, hand_source=hand_source,
                        ground_tilt_degrees=tuple(scenario.ground.tilt_degrees))


def _hand_task_arm(scenario: Scenario, model: Robot):
    """(index of the hand task's arm or None, the arm layout of the waves): the task
    arm takes no wave (its joint references stay nominal: its null-space pull)."""
    layout = model.arm_layout()
    task = scenario.dance.hand_task
    if task is None:
        return None, layout
    names = [arm.name for arm in model.arms]
    if task.arm not in names:
        raise InputError(f"dance.hand_task.arm = {task.arm!r}: must be one of the "
                         f"robot's arms ({', '.join(names)})")
    k = names.index(task.arm)
    signs = list(layout.mirror_signs)
    signs[k] = tuple(0.0 for _ in signs[k])
    return k, ArmLayout(labels=layout.labels, mirror_signs=tuple(signs))


def _hand_pose(model: Robot, q: np.ndarray, arm: int):
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q)
    return model.end_frame(model.arms[arm].name).CalcPoseInWorld(context)


def hand_task_errors(built: DanceDiagram, times: np.ndarray, q: np.ndarray,
                     start_time: float) -> dict:
    """The hand task's position and orientation errors of the true state (the
    simulated robot's hand against the task), from the dance's start_time on."""
    desired, _ = built.hand_source.sample(times)
    nominal = _hand_pose(built.model, built.initial_q, built.hand_arm).rotation()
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
    built = build_dance_diagram(scenario, compensate=compensate, meshcat=meshcat)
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
