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

import dataclasses
import math
from dataclasses import dataclass, field

from drake_walk.dance.arm_waves import ArmJointWave
from drake_walk.common.errors import InputError
from drake_walk.common.yaml_files import show
from drake_walk.gait.parameters import GaitParameters
from drake_walk.robots.model_loading import PackageSpec


# Physical ranges of a description's numbers, checked before the model is loaded.
# Drake's PD-controlled actuators are integrated implicitly (SAP), so no gain is
# unstable; but each one adds h^2 kp + h kd to its joint's inertia in the solver's
# Hessian (h the plant step, 1 ms by default). At MAX_SERVO_KP that is 10 kg m^2, 1e3
# to 1e5 times a bundled joint's own inertia and still well conditioned; far beyond (a
# gain of 1e300) the Hessian overflows or the arm's joints are lost in rounding.
SERVO_TIME_STEP = 1e-3  # [s], the plant step the bounds are set for
MAX_SERVO_KP = 1e7  # [N m / rad]: h^2 kp = 10 kg m^2
MAX_SERVO_KD = 1e4  # [N m s / rad]: h kd = 10 kg m^2
# A humanoid's CoM stands between these heights [m] (the model's leg reach then bounds
# it better, drake_walk.robots.robot.make_robot).
MIN_COM_HEIGHT, MAX_COM_HEIGHT = 0.1, 3.0
MAX_SOLE_SIZE = 1.0  # [m], a sole's length or width
MAX_FRAME_OFFSET = 2.0  # [m], a frame from the body it is fixed to
MAX_JOINT_ANGLE = 2 * math.pi  # [rad], a held position or an initial guess
MAX_NAME_LENGTH = 200  # characters of a name (robot, limb, joint, frame, body)


def _leaves(value, where: str):
    """(place, value) of every string and number inside `value` (a description or a
    part of one), in order; a mapping's keys come as places of their own."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield f"{where} key", key
            yield from _leaves(item, f"{where}.{key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from _leaves(item, f"{where}[{i}]")
    elif dataclasses.is_dataclass(value):
        for f in dataclasses.fields(value):
            yield from _leaves(getattr(value, f.name),
                               f"{where}.{f.name}" if where else f.name)
    else:
        yield where, value


def _check_text(value, where: str) -> None:
    """Every string inside `value` is a printable name, so a message that quotes it
    stays one readable line (no newline, no terminal escape codes)."""
    for place, leaf in _leaves(value, where):
        if isinstance(leaf, str) and (not leaf.isprintable()
                                      or len(leaf) > MAX_NAME_LENGTH):
            raise InputError(f"{place} = {show(leaf)}: must be printable text of at "
                             f"most {MAX_NAME_LENGTH} characters (no control "
                             f"characters)")


def _check_finite(value, where: str) -> None:
    """Every number inside `value` is finite (a NaN passes every comparison of a
    range check, and would only show up as a posture that cannot be found)."""
    for place, leaf in _leaves(value, where):
        if isinstance(leaf, float) and not math.isfinite(leaf):
            raise InputError(f"{place} = {leaf!r}: must be a finite number")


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
                raise InputError(f"{where}.{name} = {show(value)}: must be three finite "
                                 f"numbers")
        if any(abs(x) > MAX_FRAME_OFFSET for x in self.position):
            raise InputError(f"{where}.position = {show(self.position)}: each "
                             f"coordinate must be within +-{MAX_FRAME_OFFSET:g} m of "
                             f"its body (a frame on the robot)")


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
            if not (math.isfinite(value) and 0 < value <= MAX_SOLE_SIZE):
                raise InputError(f"{where}.{name} = {value!r}: must be in (0, "
                                 f"{MAX_SOLE_SIZE:g}] m (a foot)")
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
            limit = MAX_SERVO_KP if name.endswith("kp") else MAX_SERVO_KD
            if value > limit:
                raise InputError(
                    f"{where}.{name} = {value!r}: must be at most {limit:g} "
                    f"{'N m / rad' if name.endswith('kp') else 'N m s / rad'} (what "
                    f"the plant's implicit servo model integrates at its "
                    f"{SERVO_TIME_STEP:g} s step)")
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
        try:
            _check_text(self, "")
        except InputError as e:
            raise InputError(f"robot description: {e}") from None
        try:
            _check_finite(self, "")
        except InputError as e:
            raise InputError(f"robot '{self.name}': {e}") from None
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
            for k, angle in enumerate(arm.nominal_positions):
                if abs(angle) > MAX_JOINT_ANGLE:
                    raise InputError(f"{where}.nominal_positions[{k}] = {angle!r}: must "
                                     f"be within +-2 pi rad")
            if arm.mirror_signs and (len(arm.mirror_signs) != len(arm.joints) or any(
                    s not in (-1.0, 1.0) for s in arm.mirror_signs)):
                raise InputError(f"{where}.mirror_signs = {arm.mirror_signs!r}: must "
                                 f"be one +1 or -1 per joint")
        if self.arm_joint_labels and any(
                len(arm.joints) != len(self.arm_joint_labels) for arm in self.arms):
            raise InputError(f"robot '{self.name}': arm_joint_labels must name every "
                             f"joint of each arm chain, in order")
        limb_of = {}
        for kind, limbs in (("legs", self.legs), ("arms", self.arms)):
            for i, limb in enumerate(limbs):
                for joint in limb.joints:
                    if joint in limb_of:
                        raise InputError(f"robot '{self.name}': joint '{joint}' is in "
                                         f"both {limb_of[joint]}.joints and "
                                         f"{kind}[{i}].joints (a joint moves one limb)")
                    limb_of[joint] = f"{kind}[{i}]"
        for joint, position in self.held_joints.items():
            if joint in limb_of:
                raise InputError(f"robot '{self.name}': held_joints.{joint}: '{joint}' "
                                 f"is a joint of {limb_of[joint]} (a limb's joints are "
                                 f"moved by the controller, not held)")
        for name, angles in (("held_joints", self.held_joints),
                             ("initial_guess", self.initial_guess)):
            for joint, angle in angles.items():
                if abs(angle) > MAX_JOINT_ANGLE:
                    raise InputError(f"robot '{self.name}': {name}.{joint} = "
                                     f"{angle!r}: must be within +-2 pi rad")
        if self.dance and not self.arms:
            raise InputError(f"robot '{self.name}': dance has {len(self.dance)} waves "
                             f"but arms is empty: there is no arm joint to move (leave "
                             f"dance out, or describe the arms)")
        if self.arm_joint_labels and not self.arms:
            raise InputError(f"robot '{self.name}': arm_joint_labels names "
                             f"{len(self.arm_joint_labels)} arm joints but arms is "
                             f"empty (leave the labels out, or describe the arms)")
        for i, wave in enumerate(self.dance):
            if wave.joint not in self.arm_joint_labels:
                raise InputError(f"robot '{self.name}': dance[{i}].joint = "
                                 f"{wave.joint!r}: must be one of arm_joint_labels")
            wave.validate(f"robot '{self.name}': dance[{i}]")
        self.servos.validate(f"robot '{self.name}': servos")
        try:
            self.gait.validate()
        except InputError as e:
            raise InputError(f"robot '{self.name}': {e}") from None
        height = self.nominal_com_height
        if not MIN_COM_HEIGHT <= height <= MAX_COM_HEIGHT:
            raise InputError(f"robot '{self.name}': nominal_com_height = {height!r}: "
                             f"must be in [{MIN_COM_HEIGHT:g}, {MAX_COM_HEIGHT:g}] m (a "
                             f"humanoid's standing CoM height)")
        if not abs(self.body_center_height_above_com) < height:
            raise InputError(
                f"robot '{self.name}': body_center_height_above_com = "
                f"{self.body_center_height_above_com!r}: must be within "
                f"+-nominal_com_height = +-{height:g} m (the body center stands above "
                f"the soles)")
