"""A walk's embedded arm motion (walk.arm_motion), wired into the walking diagram.

The walking diagram (drake_walk.builders.walk) calls three hooks: the resolver's
options (`arm_motion_resolver_options`: the world-frame hand task's arm, whether the
arms' motion is embedded), the arm references (`add_arm_motion`: an ArmMotionSource
for waves, body-frame hand tasks and swing, a WorldHandSource for a world-frame hand
task) and the signals logged with them (`arm_motion_log_ports`: the soles' contact
wrenches, the hand targets). Without walk.arm_motion none of them adds anything.
"""

import numpy as np

from drake_walk.config.scenario import Scenario
from drake_walk.planning.arm_plan import (
    arm_motion_source,
    hand_task_layout,
    world_hand_arm,
)
from drake_walk.planning.arm_swing_gain import resolve_swing_gain
from drake_walk.robots import Robot
from drake_walk.systems.arm_motion_source import WorldHandSource
from drake_walk.systems.sole_wrenches import SoleWrenches






def arm_motion_resolver_options(scenario: Scenario, model: Robot) -> dict:
    """The KinematicResolver's keyword arguments for the scenario's arm motion."""
    config = scenario.walk.arm_motion
    if config is None:
        return {}
    return dict(hand_task_arm=world_hand_arm(config, model),
                embed_arm_motion=config.compensate)






def add_arm_motion(builder, scenario: Scenario, model: Robot, q0: np.ndarray,
                   resolver, foot_planner, com_planner, footsteps, plan,
                   duration: float):
    """Adds the scenario's arm motion sources and connects the world hand task to the
    resolver; returns the source of the arm references (None: the arms are held).
    `plan` (None for a steered walk) serves a swing matched to it."""
    config = scenario.walk.arm_motion
    if config is None:
        return None
    if plan is not None:
        resolve_swing_gain(scenario, model, q0, footsteps, plan)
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
        source.world_hand = world  # for the log
    return source


def arm_motion_log_ports(builder, sim, source) -> dict:
    """The extra signals a walk with an arm motion `source` (add_arm_motion's; None:
    none) logs: the soles' contact wrenches about their centers of pressure, the arms'
    references, the body-frame hand targets and the world-frame hand's."""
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
    if source.world_hand is not None:
        ports["world_hand_position_desired"] = source.world_hand.GetOutputPort(
            "hand_position_desired")
    return ports


def arm_motion_log(scenario: Scenario, robot: Robot, run) -> dict:
    """log.npz's arrays of a walk's arm motion (none without one): the soles' wrenches,
    the arms' references and joints, each hand target and its arm (as the scenario's
    ArmMotionSource orders them)."""
    if "sole_wrenches" not in run.signals:
        return {}
    source = hand_task_layout(scenario.walk.arm_motion, robot)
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
    if "world_hand_position_desired" in run.signals:
        log.update(world_hand_position_desired=run.signals["world_hand_position_desired"],
                   world_hand_arm=np.array(robot.arms[source.world_hand].name))
    return log



