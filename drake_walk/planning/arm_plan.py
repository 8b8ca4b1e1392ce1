"""A walk's arm motion as a plan: the ArmMotionSource of a scenario's walk.arm_motion,
its references played without the robot (for the checks before a run and for the
multibody ZMP of the plan), and the arms' manipulability.

The arms' references are a pure function of the footstep plan (the soles the swing
follows) and of time, so they are known before the walk: preflight judges them
(drake_walk.runs.arm_checks) and the multibody compensation of the plan
(drake_walk.planning.multibody_plan) moves the kinematic model's arms with them, so
that the plan allows for the arms' momentum.
"""

from dataclasses import dataclass

import numpy as np

from drake_walk.config.arm_motion import ArmMotionConfig
from drake_walk.config.scenario import Scenario
from drake_walk.dance.arm_waves import ArmLayout
from drake_walk.robots import Robot
from drake_walk.systems.arm_motion_source import ArmMotionSource, BodyHandTask

def _arm_index(model: Robot, name: str) -> int:
    return [arm.name for arm in model.arms].index(name)


def world_hand_arm(config: ArmMotionConfig | None, model: Robot) -> int | None:
    """The index (into model.arms) of the arm with a world-frame hand task, or None."""
    for hand in (config.hands if config is not None else []):
        if hand.frame == "world":
            return _arm_index(model, hand.arm)
    return None


def arm_sides(model: Robot, q0: np.ndarray) -> list[float]:
    """+1 for each arm whose hand is on the body's left (+y of the body center) at
    the nominal posture, -1 on its right."""
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q0)
    body = model.body_center_frame()
    return [1.0 if model.plant.CalcRelativeTransform(
        context, body, model.end_frame(arm.name)).translation()[1] > 0 else -1.0
        for arm in model.arms]


@dataclass(frozen=True)
class HandTaskLayout:
    """The hand tasks of an arm motion as its ArmMotionSource orders them: each
    body-frame task's arm (index into robot.arms) and whether it swings, and the
    world-frame hand's arm (or None)."""

    hand_task_arms: tuple[int, ...]
    hand_task_swings: tuple[bool, ...]
    world_hand: int | None


def hand_task_layout(config: ArmMotionConfig, model: Robot) -> HandTaskLayout:
    """The HandTaskLayout of `config` on `model` (what arm_motion_source builds)."""
    if config.swing.on:
        arms = list(range(len(model.arms)))
        return HandTaskLayout(tuple(arms), tuple(True for _ in arms),
                              world_hand_arm(config, model))
    arms = [_arm_index(model, hand.arm) for hand in config.hands if hand.frame == "body"]
    return HandTaskLayout(tuple(arms), tuple(False for _ in arms),
                          world_hand_arm(config, model))


def arm_motion_source(scenario: Scenario, model: Robot, q0: np.ndarray,
                      duration: float) -> ArmMotionSource:
    """The ArmMotionSource of the scenario's walk.arm_motion for a walk of
    `duration` [s] (a pure function of its plan: preflight plays it too)."""
    config = scenario.walk.arm_motion
    layout = model.arm_layout()
    order = hand_task_layout(config, model)
    sides = arm_sides(model, q0)
    body_hands = [hand for hand in config.hands if hand.frame == "body"]
    tasks = [BodyHandTask(arm=k, swing_side=sides[k]) if swings
             else BodyHandTask(arm=k, offset=tuple(body_hands[i].offset))
             for i, (k, swings) in enumerate(zip(order.hand_task_arms,
                                                 order.hand_task_swings))]
    signs = [list(row) for row in layout.mirror_signs]
    for k in list(order.hand_task_arms) + (
            [] if order.world_hand is None else [order.world_hand]):
        signs[k] = [0.0] * len(signs[k])  # a task arm takes no wave
    layout = ArmLayout(labels=layout.labels,
                       mirror_signs=tuple(tuple(row) for row in signs))
    return ArmMotionSource(
        model, q0, scenario.control_period, config.envelope_timing(duration),
        config.waves_for(model.description.dance), layout, tasks,
        swing_gain=config.swing.gain)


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


def planned_arm_references(scenario: Scenario, model: Robot, q0: np.ndarray, footsteps,
                           t: np.ndarray):
    """(positions, velocities) (N, arm joints) of the scenario's arm motion at the
    times t (N,) of a plan's ticks, or None when no arm moves. A world-frame hand's arm
    is taken at its joint references (its nominal posture: the plan leaves that hand's
    own motion out, centimetres of sway)."""
    config = scenario.walk.arm_motion
    if config is None or not config.moves:
        return None
    played = play_arm_motion(scenario, model, q0, footsteps, float(t[-1]))
    columns = range(played["positions"].shape[1])
    return tuple(np.column_stack([np.interp(t, played["t"], values[:, j])
                                  for j in columns])
                 for values in (played["positions"], played["velocities"]))
