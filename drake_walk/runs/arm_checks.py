"""What a walk's arm motion (walk.arm_motion) must satisfy, checked before the run.

The arms' references are a pure function of the plan, so they are played first
without the robot (drake_walk.builders.arm_motion.play_arm_motion, every control
tick): every arm joint must stay inside its position and velocity limits, and every
hand held at a pose must reach it (within REACH_TOLERANCE, once eased in). A
world-frame hand is judged by the same pose taken in the body center's frame at the
start (its reach; the walk's sway moves it by centimetres).
"""

import copy

import numpy as np

from drake_walk.planning.arm_plan import play_arm_motion
from drake_walk.planning.arm_swing_gain import resolve_swing_gain
from drake_walk.common.errors import InputError
from drake_walk.config.arm_motion import HandPoseTask
from drake_walk.config.scenario import Scenario

REACH_TOLERANCE = 0.005  # [m], how far a held hand may stay from its target


def _field_for_joint(config, arm_name: str, arms: list[str], label: str) -> str:
    """The field that moves an arm's joint: its hand task, the swing, or the waves."""
    for i, hand in enumerate(config.hands):
        if hand.arm == arm_name:
            return f"walk.arm_motion.hands[{i}]"
    if config.swing.on:
        return (f"walk.arm_motion.swing.gain = {config.swing.gain:.4g}"
                + (" (matched to the plan)" if config.swing.match_momentum else ""))
    for i, wave in enumerate(config.waves):
        if wave.joint == label:
            return f"walk.arm_motion.waves[{i}]"
    return "walk.arm_motion.robot_dance"


def check_arm_joint_motion(robot, positions: np.ndarray, velocities: np.ndarray,
                           field_of, position_hint: str = "",
                           speed_hint: str = "") -> None:
    """InputError for the first arm joint whose motion leaves its position limits or
    passes its speed limit, naming the field `field_of(column)` that moves it; the
    hints end the messages. `positions` [rad] and `velocities` [rad/s]: samples x the
    arm joints, in the order of robot.arm_q_indices()."""
    plant = robot.plant
    arm_q = robot.arm_q_indices()
    lower = plant.GetPositionLowerLimits()[arm_q]
    upper = plant.GetPositionUpperLimits()[arm_q]
    speed_limits = plant.GetVelocityUpperLimits()[robot.arm_v_indices()]
    names = [name for arm in robot.arms for name in arm.joint_names]
    low, high = positions.min(axis=0), positions.max(axis=0)
    speed = np.abs(velocities).max(axis=0)
    for column, joint in enumerate(names):
        if low[column] < lower[column] - 1e-9 or high[column] > upper[column] + 1e-9:
            raise InputError(
                f"{field_of(column)}: joint '{joint}' would reach [{low[column]:.3g}, "
                f"{high[column]:.3g}] rad, outside its limits [{lower[column]:.3g}, "
                f"{upper[column]:.3g}] rad{position_hint}")
        if speed[column] > speed_limits[column]:
            raise InputError(
                f"{field_of(column)}: joint '{joint}' would move at up to "
                f"{speed[column]:.3g} rad/s, beyond its limit of "
                f"{speed_limits[column]:g} rad/s{speed_hint}")


def check_arm_motion(scenario: Scenario, robot, q0: np.ndarray, footsteps,
                     plan) -> None:
    """InputError (one line naming the field) for an arm motion the robot cannot
    follow: a joint beyond its limits or its speed limit, a hand target out of reach.
    A swing matched to the plan gets its gain first (written into the scenario)."""
    config = scenario.walk.arm_motion
    if config is None or not config.moves:
        return
    resolve_swing_gain(scenario, robot, q0, footsteps, plan)
    duration = plan.duration
    reach = copy.deepcopy(scenario)
    reach.walk.arm_motion.hands = [
        HandPoseTask(arm=h.arm, frame="body", offset=list(h.offset))
        for h in config.hands]
    played = play_arm_motion(reach, robot, q0, footsteps, duration)
    arm_names = [arm.name for arm in robot.arms]
    columns = [(arm.name, label) for arm in robot.arms
               for label in (robot.description.arm_joint_labels
                             or [""] * len(arm.joint_names))]
    timing = config.envelope_timing(duration)
    for k, arm in enumerate(played["arms"]):
        if played["swings"][k]:
            continue
        hand = next(i for i, h in enumerate(config.hands) if h.arm == arm_names[arm])
        # Judged where the target is held in full (between the ramps).
        t = played["t"]
        held = ((t >= timing.start_time + timing.ramp_time)
                & (t <= timing.start_time + timing.duration - timing.ramp_time))
        if not held.any():
            held = np.ones(len(t), dtype=bool)
        miss = np.linalg.norm(played["targets"][held, k] - played["reached"][held, k],
                              axis=1).max()
        if miss > REACH_TOLERANCE:
            raise InputError(
                f"walk.arm_motion.hands[{hand}].offset = {config.hands[hand].offset!r}: "
                f"the hand of '{arm_names[arm]}' cannot reach it (it stays "
                f"{miss:.3g} m short; valid: a target within the arm's reach, within "
                f"{REACH_TOLERANCE:g} m)")
    check_arm_joint_motion(
        robot, played["positions"], played["velocities"],
        lambda column: _field_for_joint(config, columns[column][0], arm_names,
                                        columns[column][1]))
