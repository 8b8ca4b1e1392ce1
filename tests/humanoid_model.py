"""The bundled humanoid as the tests use it: its description, plant and names.

The tests of the core run on the default robot; this module is the one place of the
test suite that knows its limbs by name (as the robot description does)."""

from drake_walk.dance import ArmLayout
from drake_walk.robots import load_robot_description, make_robot_plant
from drake_walk.robots import nominal_posture as robot_nominal_posture

HUMANOID = load_robot_description("humanoid")
LIMB_NAMES = ("left_leg", "right_leg", "left_arm", "right_arm")
ARM_NAMES = LIMB_NAMES[2:]
ARM_JOINT_NAMES = tuple(HUMANOID.arm_joint_labels)
MIRRORED_JOINTS = tuple(label for label, sign in zip(ARM_JOINT_NAMES,
                                                     HUMANOID.arms[1].mirror_signs)
                        if sign < 0)
ARM_LAYOUT = ArmLayout(labels=ARM_JOINT_NAMES,
                       mirror_signs=tuple(tuple(arm.mirror_signs) for arm in HUMANOID.arms))
DANCE_WAVES = HUMANOID.dance
NOMINAL_COM_HEIGHT = 0.687  # [m], the paper's
HALF_STEP_WIDTH = 0.09  # [m], the paper's A


def make_humanoid_plant(time_step: float = 0.0):
    """A finalized kinematic plant of the humanoid and its Robot handles."""
    return make_robot_plant(HUMANOID, time_step)


def nominal_posture(robot, com_height: float = NOMINAL_COM_HEIGHT,
                    half_step_width: float = HALF_STEP_WIDTH):
    """The humanoid's nominal posture at the paper's CoM height and foot distance."""
    return robot_nominal_posture(robot, com_height, half_step_width)


def nominal_arm_posture(limb_name: str):
    """The nominal angles [rad] of one arm of the humanoid."""
    import numpy as np
    (arm,) = [arm for arm in HUMANOID.arms if arm.name == limb_name]
    return np.array(arm.nominal_positions)
