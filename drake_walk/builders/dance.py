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

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from drake_walk.dance import ArmLayout
from drake_walk.common.errors import InputError
from drake_walk.builders.simulation import add_replay_visualization
from drake_walk.builders.stepping import ROBOT, LoopBuilder
from drake_walk.plant import SimulatedRobot, add_servo_command_hold, add_simulated_robot
from drake_walk.robots import Robot, make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems import (
    ArmDanceSource,
    ComEstimator,
    ComRegulator,
    GroundContactMonitor,
    FixedLegsCommand,
    HandPoseSource,
    KinematicResolver,
    ZmpEstimator,
)


@dataclass
class DanceDiagram:
    diagram: object  # the one Diagram, or with `stepped` a SteppedLoop (see WalkDiagram)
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
    contact_monitor: object = None  # its GroundContactMonitor (the fall monitor reads it)


def build_dance_diagram(scenario: Scenario, compensate: bool = True,
                        meshcat=None, stepped: bool = False) -> DanceDiagram:
    """The dance diagram; with `compensate` False, the legs stay at the nominal posture.

    Built in two parts, controller and robot, joined or with `stepped` apart, as the
    walk is (drake_walk.builders.walk.build_walk_diagram). Without compensation the
    arm references drive the servos at every plant step, so the dance source and the
    fixed legs' command are the robot's."""
    description = scenario.robot_description()
    builder = LoopBuilder()
    sim = add_simulated_robot(builder.robot, description, scenario.servo_gains(),
                              scenario.plant, scenario.ground)
    plant = sim.plant
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    arm_q_indices = model.arm_q_indices()
    hand_arm, layout = _hand_task_arm(scenario, model)
    with builder.on(builder.side if compensate else ROBOT):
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
                hand_pose(model, q0, hand_arm)))
            for port in ("hand_pose_desired", "hand_velocity_desired"):
                builder.Connect(hand_source.GetOutputPort(port),
                                resolver.GetInputPort(port))
        with builder.on(ROBOT):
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
        with builder.on(ROBOT):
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
    contact_monitor = builder.AddNamedSystem(
        "ground_contact_monitor",
        GroundContactMonitor(plant, sim.robot.model_instance, sim.robot.foot_body_names()))
    builder.Connect(plant.get_contact_results_output_port(),
                    contact_monitor.GetInputPort("contact_results"))
    builder.log_all({
        "plant_state": plant.get_state_output_port(),
        "zmp_measured": zmp_estimator.GetOutputPort("zmp_measured"),
        "non_sole_contacts": contact_monitor.GetOutputPort("non_sole_contacts"),
        "arm_positions_desired": dance.GetOutputPort("arm_positions_desired"),
        "actuation": sim.net_actuation_output(),
    })
    add_replay_visualization(builder.robot, meshcat)
    name = "dance" if compensate else "dance_without_compensation"
    diagram, loggers = builder.build(name, stepped, scenario.log_period,
                                     scenario.control_period, plant.time_step())
    return DanceDiagram(diagram=diagram, plant=plant, robot=sim.robot, sim=sim,
                        initial_q=q0, com_desired=com_desired, loggers=loggers,
                        model=model, hand_arm=hand_arm, hand_source=hand_source,
                        ground_tilt_degrees=tuple(scenario.ground.tilt_degrees),
                        contact_monitor=contact_monitor)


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


def hand_pose(model: Robot, q: np.ndarray, arm: int):
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q)
    return model.end_frame(model.arms[arm].name).CalcPoseInWorld(context)


