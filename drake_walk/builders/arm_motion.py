"""A walk's embedded arm motion (walk.arm_motion), wired into the walking diagram.

The walking diagram (drake_walk.builders.walk) calls three hooks: the resolver's
options (`arm_motion_resolver_options`: the world-frame hand task's arm, whether the
arms' motion is embedded), the arm references (`add_arm_motion`: an ArmMotionSource
for waves, body-frame hand tasks and swing, a WorldHandSource for a world-frame hand
task) and the signals logged with them (`arm_motion_log_ports`: the soles' contact
wrenches, the hand targets). Without walk.arm_motion none of them adds anything.
"""

import numpy as np

from drake_walk.config.arm_motion import ArmMotionConfig
from drake_walk.config.scenario import Scenario
from drake_walk.dance.arm_waves import ArmLayout
from drake_walk.robots import Robot
from drake_walk.systems.arm_motion_source import (
    ArmMotionSource,
    BodyHandTask,
    WorldHandSource,
)
from drake_walk.systems.sole_wrenches import SoleWrenches


def _arm_index(model: Robot, name: str) -> int:
    return [arm.name for arm in model.arms].index(name)


def world_hand_arm(config: ArmMotionConfig | None, model: Robot) -> int | None:
    """The index (into model.arms) of the arm with a world-frame hand task, or None."""
    for hand in (config.hands if config is not None else []):
        if hand.frame == "world":
            return _arm_index(model, hand.arm)
    return None


def arm_motion_resolver_options(scenario: Scenario, model: Robot) -> dict:
    """The KinematicResolver's keyword arguments for the scenario's arm motion."""
    config = scenario.walk.arm_motion
    if config is None:
        return {}
    return dict(hand_task_arm=world_hand_arm(config, model),
                embed_arm_motion=config.compensate)


def arm_sides(model: Robot, q0: np.ndarray) -> list[float]:
    """+1 for each arm whose hand is on the body's left (+y of the body center) at
    the nominal posture, -1 on its right."""
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q0)
    body = model.body_center_frame()
    return [1.0 if model.plant.CalcRelativeTransform(
        context, body, model.end_frame(arm.name)).translation()[1] > 0 else -1.0
        for arm in model.arms]


def arm_motion_source(scenario: Scenario, model: Robot, q0: np.ndarray,
                      duration: float) -> ArmMotionSource:
    """The ArmMotionSource of the scenario's walk.arm_motion for a walk of
    `duration` [s] (a pure function of its plan: preflight plays it too)."""
    config = scenario.walk.arm_motion
    layout = model.arm_layout()
    tasks = []
    signs = [list(row) for row in layout.mirror_signs]
    if config.swing.gain > 0:
        tasks = [BodyHandTask(arm=k, swing_side=side)
                 for k, side in enumerate(arm_sides(model, q0))]
    for hand in config.hands:
        k = _arm_index(model, hand.arm)
        if hand.frame == "body":
            tasks.append(BodyHandTask(arm=k, offset=tuple(hand.offset)))
    for k in [task.arm for task in tasks] + [
            i for i in [world_hand_arm(config, model)] if i is not None]:
        signs[k] = [0.0] * len(signs[k])  # a task arm takes no wave
    layout = ArmLayout(labels=layout.labels,
                       mirror_signs=tuple(tuple(row) for row in signs))
    return ArmMotionSource(
        model, q0, scenario.control_period, config.envelope_timing(duration),
        config.waves_for(model.description.dance), layout, tasks,
        swing_gain=config.swing.gain)


def add_arm_motion(builder, scenario: Scenario, model: Robot, q0: np.ndarray,
                   resolver, foot_planner, com_planner, duration: float):
    """Adds the scenario's arm motion sources and connects the world hand task to the
    resolver; returns the source of the arm references (None: the arms are held)."""
    config = scenario.walk.arm_motion
    if config is None:
        return None
    source = builder.AddNamedSystem("arm_motion", arm_motion_source(
        scenario, model, q0, duration))
    if source.HasInputPort("body_orientation_desired"):
        for port in ("left_sole_pose_desired", "left_sole_velocity_desired",
                     "right_sole_pose_desired", "right_sole_velocity_desired",
                     "body_orientation_desired"):
            builder.Connect(foot_planner.GetOutputPort(port), source.GetInputPort(port))
    k = world_hand_arm(config, model)
    if k is not None:
        hand = next(h for h in config.hands if h.frame == "world")
        context = model.plant.CreateDefaultContext()
        model.plant.SetPositions(context, q0)
        pose = model.end_frame(model.arms[k].name).CalcPoseInWorld(context)
        world = builder.AddNamedSystem("world_hand_source", WorldHandSource(
            pose, model.plant.CalcCenterOfMassPositionInWorld(context), hand.offset,
            config.envelope_timing(duration)))
        for port in ("com_desired", "com_velocity_desired"):
            builder.Connect(com_planner.GetOutputPort(port), world.GetInputPort(port))
        for port in ("hand_pose_desired", "hand_velocity_desired"):
            builder.Connect(world.GetOutputPort(port), resolver.GetInputPort(port))
    return source


def arm_motion_log_ports(builder, sim, source) -> dict:
    """The extra signals a walk with an arm motion `source` (add_arm_motion's; None:
    none) logs: the soles' contact wrenches about their centers of pressure, the arms'
    references and the body-frame hand targets."""
    if source is None:
        return {}
    wrenches = builder.AddNamedSystem("sole_wrenches", SoleWrenches(
        sim.plant, sim.robot.foot_body_names()))
    builder.Connect(sim.plant.get_contact_results_output_port(),
                    wrenches.GetInputPort("contact_results"))
    ports = {"sole_wrenches": wrenches.GetOutputPort("sole_wrenches"),
             "arm_positions_desired": source.GetOutputPort("arm_positions_desired")}
    if source.hand_task_count:
        ports["hand_positions_desired"] = source.GetOutputPort("hand_positions_desired")
    return ports


def arm_motion_log(diagram, robot: Robot, run) -> dict:
    """log.npz's arrays of a walk's arm motion (none without one): the soles' wrenches,
    the arms' references and joints, each hand target and its arm."""
    if "sole_wrenches" not in run.signals:
        return {}
    source = diagram.GetSubsystemByName("arm_motion")
    log = dict(sole_wrenches=run.signals["sole_wrenches"],
               arm_positions_desired=run.signals["arm_positions_desired"],
               arm_q_indices=np.asarray(robot.arm_q_indices(), dtype=int),
               arm_joint_names=np.array([name for arm in robot.arms
                                         for name in arm.joint_names]))
    if "hand_positions_desired" in run.signals:
        log.update(hand_positions_desired=run.signals["hand_positions_desired"],
                   hand_task_arms=np.array([robot.arms[k].name
                                            for k in source.hand_task_arms]),
                   hand_task_swings=np.array(source.hand_task_swings))
    return log


def play_arm_motion(scenario: Scenario, model: Robot, q0: np.ndarray, footsteps,
                    duration: float) -> dict:
    """The scenario's arm references played without the robot (the ArmMotionSource
    fed by the planned soles, every control tick of a walk of `duration` [s]): t (N),
    positions and velocities (N, arm joints), each task hand's target and reached
    position in the body center's frame (N, k, 3) and its arm indices."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput

    from drake_walk.systems import SwingFootPlanner

    builder = DiagramBuilder()
    source = builder.AddNamedSystem("arm_motion", arm_motion_source(
        scenario, model, q0, duration))
    if source.HasInputPort("body_orientation_desired"):
        planner = builder.AddNamedSystem("swing_foot_planner", SwingFootPlanner(
            footsteps, scenario.walk.step_height,
            max(size.length for size in model.sole_sizes),
            max(size.width for size in model.sole_sizes)))
        for port in ("left_sole_pose_desired", "left_sole_velocity_desired",
                     "right_sole_pose_desired", "right_sole_velocity_desired",
                     "body_orientation_desired"):
            builder.Connect(planner.GetOutputPort(port), source.GetInputPort(port))
    period = scenario.control_period
    loggers = {name: LogVectorOutput(source.GetOutputPort(name), builder, period)
               for name in ("arm_positions_desired", "arm_velocities_desired",
                            "hand_positions_desired")}
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(duration)
    root = simulator.get_context()
    logs = {name: logger.FindLog(root) for name, logger in loggers.items()}
    t = logs["arm_positions_desired"].sample_times()
    positions = logs["arm_positions_desired"].data().T
    k = source.hand_task_count
    targets = logs["hand_positions_desired"].data().T.reshape(len(t), k, 3)
    reached = np.zeros_like(targets)
    if k:
        context = model.plant.CreateDefaultContext()
        q = np.array(q0, dtype=float)
        body = model.body_center_frame()
        hands = [model.end_frame(model.arms[a].name) for a in source.hand_task_arms]
        for i, row in enumerate(positions):
            q[model.arm_q_indices()] = row
            model.plant.SetPositions(context, q)
            for j, frame in enumerate(hands):
                reached[i, j] = model.plant.CalcRelativeTransform(
                    context, body, frame).translation()
    return dict(t=t, positions=positions,
                velocities=logs["arm_velocities_desired"].data().T,
                targets=targets, reached=reached, arms=list(source.hand_task_arms),
                swings=list(source.hand_task_swings))


def arm_manipulability(model: Robot, q: np.ndarray) -> dict:
    """Each arm's manipulability sqrt(det(J J^T)) at q, of its hand's 6-row Jacobian
    in the body center's frame (0 at a singular posture; m^3/rad^3 units mixed, so
    comparable between postures of one arm), and its smallest singular value."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from drake_walk.dance.hand_ik import manipulability

    plant = model.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    body = model.body_center_frame()
    figures = {}
    for arm in model.arms:
        J = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, model.end_frame(arm.name), np.zeros(3),
            body, body)[:, arm.v_indices]
        figures[arm.name] = dict(joints=len(arm.v_indices),
                                 manipulability=manipulability(J),
                                 smallest_singular_value=float(
                                     np.linalg.svd(J, compute_uv=False)[-1]))
    return figures
