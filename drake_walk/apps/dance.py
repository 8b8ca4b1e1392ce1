"""The dance diagram (paper Sec. VI, first experiment): arms dance, legs keep the CoM.

Arm joint references (Fig. 5) enter the kinematic resolver as embedded joint-space
motions; both soles are held where they stand (the right leg is the base limb, the left
foot an embedded end-point motion at rest); a CoM regulator on the encoder estimate
commands the CoM velocity. The resolver's joint commands drive the plant's servos.
Without compensation the same arm motion is played with the legs held at the nominal
posture: the baseline that shows what the resolver buys.
"""

import copy
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import StartMeshcat
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_walk.analysis import save_log, true_com, write_report
from drake_walk.apps.simulation import (
    add_loggers,
    add_replay_visualization,
    scenario_text,
    simulate,
    write_replay,
)
from drake_walk.apps.walk import fall_monitor
from drake_walk.output import atomic_output_dir
from drake_walk.plant import add_servo_command_hold, add_simulated_robot
from drake_walk.robots import Robot, description_yaml, make_robot_plant, nominal_posture
from drake_walk.scenario import Scenario
from drake_walk.systems import (
    ArmDanceSource,
    ComEstimator,
    ComRegulator,
    FixedLegsCommand,
    KinematicResolver,
    ZmpEstimator,
)


@dataclass
class DanceDiagram:
    diagram: object
    plant: object
    robot: Robot  # the simulated robot's handles
    initial_q: np.ndarray
    com_desired: np.ndarray
    loggers: dict


def build_dance_diagram(scenario: Scenario, compensate: bool = True,
                        meshcat=None) -> DanceDiagram:
    """The dance diagram; with `compensate` False, the legs stay at the nominal posture."""
    description = scenario.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, scenario, description)
    plant = sim.plant
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    arm_q_indices = model.arm_q_indices()
    dance = builder.AddNamedSystem("arm_dance", ArmDanceSource(
        scenario.dance, scenario.dance.waves_for(description.dance),
        model.arm_layout(), q0[arm_q_indices]))
    com_desired = np.array([0.0, 0.0, scenario.gait.com_height])

    if compensate:
        resolver = builder.AddNamedSystem("kinematic_resolver", KinematicResolver(
            model, q0, scenario.control_period, scenario.gait.com_height,
            initial_base=1, gains=scenario.resolver,
            actuated_v_indices=sim.actuated_v_indices()))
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
    })
    add_replay_visualization(builder, meshcat)
    diagram = builder.Build()
    diagram.set_name("dance" if compensate else "dance_without_compensation")
    return DanceDiagram(diagram=diagram, plant=plant, robot=sim.robot,
                        initial_q=q0, com_desired=com_desired, loggers=loggers)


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
        arm_joint_names=position_names[arm_q_indices], arm_q_indices=arm_q_indices,
        model_file=np.array(built.robot.model_file),
        robot_yaml=np.array(description_yaml(built.robot.description)),
        scenario_yaml=np.array(scenario_text(scenario)),
        sim_time_s=np.array(run.sim_time_s), wall_time_s=np.array(run.wall_time_s))
    with atomic_output_dir(out_dir) as staging:
        save_log(staging, log)
        metrics = write_report(log, staging)
        if meshcat is not None:
            write_replay(meshcat, staging / "replay.html")
    return metrics
