"""What a robot is to drake-walk: a robot description, one YAML file per robot.

Everything the core needs to know about a particular humanoid is here and nowhere else
(in the spirit of mc_rtc's robot modules): the model, its body center, its two legs with
their sole frames and rectangles, its arms with their hand frames and nominal posture,
the joints that belong to no limb (held where they are), the initial guess of the
standing posture, the nominal CoM height and the robot's own dance. The core asks a
description (through `drake_walk.robots.Robot`) and never names a body or joint itself.

A description is loaded with `pydrake.common.yaml.yaml_load_typed` after every key has
been checked against these dataclasses, so a misspelled field is named in the error.
Frames: world z up; a sole frame sits at the center of its sole rectangle, on the sole
plane, x forward, z up.
"""

import math
from dataclasses import dataclass, field

from drake_walk.dance.arm_waves import ArmJointWave
from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GaitParameters
from drake_walk.robots.model_loading import PackageSpec


@dataclass
class FrameDescription:
    """A frame of the model: an existing frame by name, or a body plus an offset."""

    frame: str = ""  # an existing frame of the model (a URDF <frame>, a link's frame)
    body: str = ""  # or: the body the frame is fixed to ...
    position: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m]
    rpy: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # [rad]

    def validate(self, where: str) -> None:
        if bool(self.frame) == bool(self.body):
            raise InputError(f"{where}: give either 'frame' (an existing frame) or "
                             f"'body' (a body plus position and rpy), not "
                             f"{'both' if self.frame else 'neither'}")
        for name in ("position", "rpy"):
            value = getattr(self, name)
            if len(value) != 3 or not all(math.isfinite(x) for x in value):
                raise InputError(f"{where}.{name} = {value!r}: must be three finite "
                                 f"numbers")


@dataclass
class SoleDescription(FrameDescription):
    """A sole frame (center of the sole rectangle, on the sole plane) and its size."""

    length: float = 0.0  # [m], along the sole frame's x
    width: float = 0.0  # [m], along its y
    # > 0: the sole touches the ground through 4 spheres of this radius [m] at the
    # rectangle's corners (bottoms on the sole plane), and the foot's own collision
    # geometry takes no part in contact. Point contact between a convex mesh and the
    # ground is a single point: no ZMP inside the sole from it. 0: the model's own
    # collision geometry is the sole (its URDF has corner spheres, as the humanoid's).
    contact_sphere_radius: float = 0.0

    def validate(self, where: str) -> None:
        super().validate(where)
        for name in ("length", "width"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{where}.{name} = {value!r}: must be > 0 m")
        radius = self.contact_sphere_radius
        if not (math.isfinite(radius) and 0 <= radius <= min(self.length, self.width) / 2):
            raise InputError(f"{where}.contact_sphere_radius = {radius!r}: must be >= 0 "
                             f"m and at most half the sole's width")


@dataclass
class LegDescription:
    """A leg: its joint chain from the body center outward and its sole."""

    name: str = ""
    joints: list[str] = field(default_factory=list)
    sole: SoleDescription = field(default_factory=SoleDescription)


@dataclass
class ArmDescription:
    """An arm: its joint chain from the body center outward, its hand frame, and its
    nominal joint angles."""

    name: str = ""
    joints: list[str] = field(default_factory=list)
    hand: FrameDescription = field(default_factory=FrameDescription)
    nominal_positions: list[float] = field(default_factory=list)  # [rad], per joint
    # The sign a dance wave takes on each joint of this arm: -1 where the joint's axis
    # mirrors about the sagittal plane relative to the first arm (roll and yaw joints).
    mirror_signs: list[float] = field(default_factory=list)


@dataclass
class ServoGains:
    """Joint servo gains: Drake's PD-controlled actuators (effort limits from the
    model), per kind of joint."""

    leg_kp: float = 0.0  # [N m / rad]
    leg_kd: float = 0.0  # [N m s / rad]
    arm_kp: float = 0.0  # [N m / rad]
    arm_kd: float = 0.0  # [N m s / rad]
    held_kp: float = 0.0  # [N m / rad], joints of no limb (waist, neck, fingers)
    held_kd: float = 0.0  # [N m s / rad]

    def validate(self, where: str, legs_must_hold: bool = True) -> None:
        """InputError naming the first gain out of range; with legs_must_hold, also a
        leg gain of zero (a robot description must stand; a scenario may make the
        legs limp on purpose, to see a fall)."""
        for name in ("leg_kp", "leg_kd", "arm_kp", "arm_kd", "held_kp", "held_kd"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"{where}.{name} = {value!r}: must be >= 0")
        if legs_must_hold and self.leg_kp <= 0:
            raise InputError(f"{where}.leg_kp = {self.leg_kp!r}: must be > 0 (the legs "
                             f"carry the robot)")


# A package the model's package:// URLs name: an installed Python distribution and a
# folder inside it, or a plain folder (drake_walk.robots.model_loading.PackageSpec).
PackageDescription = PackageSpec


@dataclass
class RobotDescription:
    """One robot, as the core needs it."""

    name: str = ""
    # The model: a package:// URL, or a file path relative to the description file.
    model: str = ""
    # The packages the model's package:// URLs name, registered before it is parsed:
    # {name, distribution, path} (a folder inside an installed Python distribution) or
    # {name, folder} (a folder, absolute or relative to the description file).
    packages: list[PackageSpec] = field(default_factory=list)
    body_center: str = ""  # the floating body (the paper's body center)
    legs: list[LegDescription] = field(default_factory=list)  # left, then right
    arms: list[ArmDescription] = field(default_factory=list)
    # Joints of no limb (waist, neck, fingers): held at these positions [rad].
    held_joints: dict[str, float] = field(default_factory=dict)
    # False: the robot's links do not collide with each other (real models' collision
    # meshes of neighbouring links overlap, and the arms brush the torso); they still
    # collide with the ground, so a fall is seen.
    self_collision: bool = True
    # Initial guess of the standing posture's inverse kinematics [rad], per joint
    # (joints not named start at zero), and of the body center's height above the CoM.
    initial_guess: dict[str, float] = field(default_factory=dict)
    body_center_height_above_com: float = 0.06  # [m]
    nominal_com_height: float = 0.0  # [m], the CoM height of the standing posture
    # The gait that suits the robot (step length and width, period, CoM height) and its
    # servo gains: the defaults of a scenario that walks this robot.
    gait: GaitParameters = field(default_factory=GaitParameters)
    servos: ServoGains = field(default_factory=ServoGains)
    # The generic name of each arm joint, by its place in the chain; dance waves name
    # arm joints by these labels, on every arm at once.
    arm_joint_labels: list[str] = field(default_factory=list)
    dance: list[ArmJointWave] = field(default_factory=list)  # the robot's own dance

    def validate(self) -> None:
        """Checks what can be checked without the model (names are checked against
        the model when it is loaded, by drake_walk.robots.robot.make_robot)."""
        if not self.name:
            raise InputError("robot description: 'name' is missing")
        if not self.model:
            raise InputError(f"robot '{self.name}': 'model' is missing (a package:// "
                             f"URL or a file)")
        if not self.body_center:
            raise InputError(f"robot '{self.name}': 'body_center' is missing")
        if len(self.legs) != 2:
            raise InputError(f"robot '{self.name}': legs has {len(self.legs)} entries: "
                             f"a biped has exactly two (left, then right)")
        limb_names = [limb.name for limb in (*self.legs, *self.arms)]
        if len(set(limb_names)) != len(limb_names) or not all(limb_names):
            raise InputError(f"robot '{self.name}': limb names {limb_names!r} must be "
                             f"unique and not empty")
        for i, leg in enumerate(self.legs):
            if not leg.joints:
                raise InputError(f"robot '{self.name}': legs[{i}].joints is empty")
            leg.sole.validate(f"robot '{self.name}': legs[{i}].sole")
        for i, arm in enumerate(self.arms):
            where = f"robot '{self.name}': arms[{i}]"
            if not arm.joints:
                raise InputError(f"{where}.joints is empty")
            arm.hand.validate(f"{where}.hand")
            if len(arm.nominal_positions) != len(arm.joints):
                raise InputError(
                    f"{where}.nominal_positions has {len(arm.nominal_positions)} "
                    f"values for {len(arm.joints)} joints")
            if arm.mirror_signs and (len(arm.mirror_signs) != len(arm.joints) or any(
                    s not in (-1.0, 1.0) for s in arm.mirror_signs)):
                raise InputError(f"{where}.mirror_signs = {arm.mirror_signs!r}: must "
                                 f"be one +1 or -1 per joint")
        if self.arm_joint_labels and any(
                len(arm.joints) != len(self.arm_joint_labels) for arm in self.arms):
            raise InputError(f"robot '{self.name}': arm_joint_labels must name every "
                             f"joint of each arm chain, in order")
        for i, wave in enumerate(self.dance):
            if wave.joint not in self.arm_joint_labels:
                raise InputError(f"robot '{self.name}': dance[{i}].joint = "
                                 f"{wave.joint!r}: must be one of arm_joint_labels")
        self.servos.validate(f"robot '{self.name}': servos")
        try:
            self.gait.validate()
        except InputError as e:
            raise InputError(f"robot '{self.name}': {e}") from None
        if not (math.isfinite(self.nominal_com_height) and self.nominal_com_height > 0):
            raise InputError(f"robot '{self.name}': nominal_com_height = "
                             f"{self.nominal_com_height!r}: must be > 0 m")
