"""A robot inside a MultibodyPlant: loading it from its description, and its handles.

`add_robot` loads a description's model into a plant (before Finalize), adding the sole
and hand frames the description defines as a body plus an offset; `make_robot` checks
every name of the description against the finalized plant and returns the `Robot`
handles the core uses: the body center, the legs and their soles, the arms and their
hands, the joints of no limb, and the index sets of each in q and v.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.geometry import AddContactMaterial, ProximityProperties, Sphere
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import Body, FixedOffsetFrame, Frame, ModelInstanceIndex

from drake_walk.dance.arm_waves import ArmLayout
from drake_walk.common.errors import InputError
from drake_walk.common.paths import MODELS_PACKAGE_NAME, models_dir
from drake_walk.robots.description import FrameDescription, RobotDescription
from drake_walk.robots.model_loading import (
    load_model,
    model_path,
    read_model_text,
    register_package,
    resolve_package_folder,
)


@dataclass(frozen=True)
class Limb:
    """One limb, a joint chain from the body center outward."""
    name: str                       # as the description names it
    joint_names: tuple[str, ...]    # from the body center outward
    end_frame_name: str             # the sole frame of a leg, the hand frame of an arm
    q_indices: np.ndarray           # int array: positions of its joints in the plant's q
    v_indices: np.ndarray           # int array: their velocities in the plant's v


@dataclass(frozen=True)
class SoleSize:
    """A sole rectangle, centered on its sole frame."""
    length: float  # [m], along the sole frame's x
    width: float   # [m], along its y


@dataclass(frozen=True)
class Robot:
    """Handles on a robot inside a finalized plant, as its description defines it."""
    plant: MultibodyPlant
    model_instance: ModelInstanceIndex
    description: RobotDescription
    limbs: dict[str, Limb]          # the legs (left, right), then the arms
    model_file: str                 # the model file, repository-relative when bundled

    @property
    def name(self) -> str:
        return self.description.name

    @property
    def legs(self) -> tuple[Limb, Limb]:
        """The two legs: left, then right (index = the `base_limb` of the systems)."""
        return tuple(self.limbs[leg.name] for leg in self.description.legs)

    @property
    def arms(self) -> tuple[Limb, ...]:
        return tuple(self.limbs[arm.name] for arm in self.description.arms)

    @property
    def sole_sizes(self) -> tuple[SoleSize, SoleSize]:
        return tuple(SoleSize(leg.sole.length, leg.sole.width)
                     for leg in self.description.legs)

    @property
    def swing_sole_size(self) -> tuple[float, float]:
        """(length, width) [m] of the larger sole rectangle, the one a swing's corners
        are checked with against the terrain (gait.swing)."""
        return (max(size.length for size in self.sole_sizes),
                max(size.width for size in self.sole_sizes))

    def body_center(self) -> Body:
        """The floating body (the paper's body center)."""
        return self.plant.GetBodyByName(self.description.body_center, self.model_instance)

    def body_center_frame(self) -> Frame:
        return self.body_center().body_frame()

    def end_frame(self, limb_name: str) -> Frame:
        """The end frame of a limb: a sole frame for a leg, a hand frame for an arm."""
        return self.plant.GetFrameByName(self.limbs[limb_name].end_frame_name,
                                         self.model_instance)

    def sole_frames(self) -> tuple[Frame, Frame]:
        return tuple(self.end_frame(leg.name) for leg in self.legs)

    def foot_body_names(self) -> tuple[str, str]:
        """The bodies the sole frames are fixed to (what touches the ground)."""
        return tuple(frame.body().name() for frame in self.sole_frames())

    def arm_q_indices(self) -> np.ndarray:
        """The arms' positions in q, arm after arm (the order of the arm ports)."""
        return _concatenate([arm.q_indices for arm in self.arms])

    def arm_v_indices(self) -> np.ndarray:
        return _concatenate([arm.v_indices for arm in self.arms])

    def arm_layout(self) -> ArmLayout:
        """How the arm joints line up for a dance wave: the description's joint labels
        and each arm's mirror signs (+1 where none are given)."""
        return ArmLayout(
            labels=tuple(self.description.arm_joint_labels),
            mirror_signs=tuple(tuple(arm.mirror_signs or [1.0] * len(arm.joints))
                               for arm in self.description.arms))

    def held_q_indices(self) -> np.ndarray:
        """The positions in q of the joints of no limb (held at their nominal)."""
        return np.array([self._joint(name).position_start()
                         for name in self.description.held_joints], dtype=int)

    def held_v_indices(self) -> np.ndarray:
        return np.array([self._joint(name).velocity_start()
                         for name in self.description.held_joints], dtype=int)

    def floating_q_indices(self) -> np.ndarray:
        """The body center's 7 positions in q: quaternion (w, x, y, z), then position."""
        start = self.body_center().floating_positions_start()
        return np.arange(start, start + 7)

    def floating_v_indices(self) -> np.ndarray:
        """The body center's 6 velocities in v: angular [rad/s], then translational."""
        start = self.body_center().floating_velocities_start_in_v()
        return np.arange(start, start + 6)

    def body_center_height_index(self) -> int:
        """The index in q of the body center's height (z of the floating base)."""
        return int(self.floating_q_indices()[6])

    def leg_length(self) -> float:
        """The first leg's length [m]: from its first joint (the hip) to its last (the
        ankle), every joint at zero (straight)."""
        context = self.plant.CreateDefaultContext()
        leg = self.legs[0]

        def origin(joint_name):
            return self._joint(joint_name).frame_on_child().CalcPoseInWorld(
                context).translation()

        return float(np.linalg.norm(origin(leg.joint_names[0])
                                    - origin(leg.joint_names[-1])))

    def _joint(self, name: str):
        return self.plant.GetJointByName(name, self.model_instance)


def _concatenate(arrays) -> np.ndarray:
    return np.concatenate(arrays) if arrays else np.zeros(0, dtype=int)


def _end_frame_name(limb_name: str, frame: FrameDescription) -> str:
    return frame.frame or f"{limb_name}_end"


def _end_frames(description: RobotDescription):
    """(limb name, frame description) of every limb: the legs' soles, the arms' hands."""
    return ([(leg.name, leg.sole) for leg in description.legs]
            + [(arm.name, arm.hand) for arm in description.arms])


def resolve_model_file(description: RobotDescription, parser: Parser) -> str:
    """The model's file on this machine, from its package:// or file:// URL or its
    path (InputError naming `model` for a URL that names no file of its package)."""
    try:
        return str(model_path(description.model, parser.package_map()))
    except ValueError as e:
        raise InputError(f"robot '{description.name}': model = "
                         f"'{description.model}': {e}") from None


def add_robot(plant: MultibodyPlant, description: RobotDescription,
              parser: Parser | None = None, notes: list[str] | None = None
              ) -> tuple[ModelInstanceIndex, str]:
    """Adds the described robot to `plant` (before Finalize).

    Registers drake-walk's own models/ as the package `drake_walk_models` and every
    package of the description, then loads the model through
    drake_walk.robots.model_loading (meshes Drake refuses converted, mimic tags on
    fixed joints dropped, massless movable bodies given a small inertia, actuators
    added where the model declares none; a model that needs none of it loads as it
    is). Frames given as a body plus an offset are added to the plant, and, if the
    plant has a SceneGraph, the corner spheres of soles that ask for them (see
    SoleDescription.contact_sphere_radius; call `apply_contact_filters` after
    Finalize). What the loading patched is appended to `notes` if given. Returns the
    model instance and the model file's label (see model_file_label).
    """
    parser = parser if parser is not None else Parser(plant)
    package_map = parser.package_map()
    if not package_map.Contains(MODELS_PACKAGE_NAME):
        package_map.AddPackageXml(str(models_dir() / "package.xml"))
    for i, package in enumerate(description.packages):
        try:
            register_package(package_map, package.name, resolve_package_folder(package))
        except ValueError as e:
            raise InputError(f"robot '{description.name}': packages[{i}]: {e}") from None
    model_file = resolve_model_file(description, parser)
    try:
        read_model_text(Path(model_file))  # a folder, an unreadable file: said so
        model_instance, load_notes = load_model(plant, model_file, parser=parser)
    except (ValueError, OSError) as e:
        raise InputError(f"robot '{description.name}': model = "
                         f"'{description.model}': {e}") from None
    if notes is not None:
        notes.extend(load_notes)
    for limb_name, frame in _end_frames(description):
        if frame.frame:
            continue
        if not plant.HasBodyNamed(frame.body, model_instance):
            raise InputError(f"robot '{description.name}': {limb_name}: body "
                             f"'{frame.body}' is not in the model")
        plant.AddFrame(FixedOffsetFrame(
            _end_frame_name(limb_name, frame),
            plant.GetBodyByName(frame.body, model_instance).body_frame(),
            RigidTransform(RollPitchYaw(frame.rpy), frame.position)))
    if plant.geometry_source_is_registered():
        _add_sole_contact_spheres(plant, model_instance, description)
    return model_instance, model_file_label(model_file)


# The corner spheres' contact, as the humanoid's URDF gives its own (Drake's point
# contact: stiffness [N/m], Hunt-Crossley dissipation [s/m], friction).
SOLE_SPHERE_STIFFNESS = 3e5
SOLE_SPHERE_DISSIPATION = 20.0
SOLE_SPHERE_FRICTION = 1.0
SOLE_SPHERE_PREFIX = "drake_walk_sole_corner"


def sole_corner_positions(sole) -> np.ndarray:
    """The 4 sphere centers (4 x 3) of a sole that asks for corner spheres, in the sole
    frame: at the rectangle's corners, their bottoms on the sole plane."""
    half_length, half_width, r = sole.length / 2, sole.width / 2, sole.contact_sphere_radius
    return np.array([[x, y, r] for x in (half_length, -half_length)
                     for y in (half_width, -half_width)])


def _add_sole_contact_spheres(plant, model_instance, description) -> None:
    for leg in description.legs:
        sole = leg.sole
        if sole.contact_sphere_radius <= 0:
            continue
        frame = plant.GetFrameByName(_end_frame_name(leg.name, sole), model_instance)
        X_BS = frame.GetFixedPoseInBodyFrame()
        properties = ProximityProperties()
        AddContactMaterial(
            dissipation=SOLE_SPHERE_DISSIPATION,
            point_stiffness=SOLE_SPHERE_STIFFNESS,
            friction=CoulombFriction(SOLE_SPHERE_FRICTION, SOLE_SPHERE_FRICTION),
            properties=properties)
        for k, p_SC in enumerate(sole_corner_positions(sole)):
            plant.RegisterCollisionGeometry(
                frame.body(), X_BS @ RigidTransform(p_SC),
                Sphere(sole.contact_sphere_radius),
                f"{SOLE_SPHERE_PREFIX}_{leg.name}_{k}", properties)


def apply_contact_filters(plant: MultibodyPlant, scene_graph, robot: "Robot") -> None:
    """After Finalize: a foot whose sole has corner spheres touches nothing with its
    own collision geometry (the spheres are its contact), and a robot without
    self_collision has none. Every other link still collides with the ground."""
    from pydrake.geometry import CollisionFilterDeclaration, GeometrySet

    inspector = scene_graph.model_inspector()
    everything = GeometrySet(list(inspector.GetAllGeometryIds()))
    manager = scene_graph.collision_filter_manager()
    description = robot.description
    for leg, frame in zip(description.legs, robot.sole_frames()):
        if leg.sole.contact_sphere_radius <= 0:
            continue
        own = [g for g in plant.GetCollisionGeometriesForBody(frame.body())
               if not inspector.GetName(g).endswith(
                   tuple(f"{SOLE_SPHERE_PREFIX}_{leg.name}_{k}" for k in range(4)))]
        if own:
            manager.Apply(CollisionFilterDeclaration().ExcludeBetween(
                GeometrySet(own), everything))
    if not description.self_collision:
        robot_geometries = [g for index in plant.GetBodyIndices(robot.model_instance)
                            for g in plant.GetCollisionGeometriesForBody(
                                plant.get_body(index))]
        manager.Apply(CollisionFilterDeclaration().ExcludeWithin(
            GeometrySet(robot_geometries)))


def make_robot(plant: MultibodyPlant, model_instance: ModelInstanceIndex,
               description: RobotDescription, model_file: str = "") -> Robot:
    """The Robot handles for a finalized plant that holds the described robot.

    Raises InputError naming the description field whose body, joint or frame is not
    in the model, or whose leg is not a chain from the body center to its sole."""
    if not plant.is_finalized():
        raise RuntimeError("make_robot needs a finalized plant (call plant.Finalize())")
    name = description.name

    def require_joint(joint: str, where: str):
        if not plant.HasJointNamed(joint, model_instance):
            raise InputError(f"robot '{name}': {where}: joint '{joint}' is not in the "
                             f"model")
        return plant.GetJointByName(joint, model_instance)

    if not plant.HasBodyNamed(description.body_center, model_instance):
        raise InputError(f"robot '{name}': body_center = '{description.body_center}' "
                         f"is not a body of the model")
    center = plant.GetBodyByName(description.body_center, model_instance)
    if not center.is_floating_base_body():
        raise InputError(f"robot '{name}': body_center = '{description.body_center}' "
                         f"is not the model's floating base")
    limbs = {}
    kinds = [("legs", leg, leg.sole) for leg in description.legs] + [
        ("arms", arm, arm.hand) for arm in description.arms]
    indices = {"legs": 0, "arms": 0}
    for kind, limb, frame in kinds:
        where = f"{kind}[{indices[kind]}]"
        indices[kind] += 1
        joints = [require_joint(j, f"{where}.joints") for j in limb.joints]
        for joint in joints:
            if joint.num_positions() != 1 or joint.num_velocities() != 1:
                raise InputError(f"robot '{name}': {where}.joints: '{joint.name()}' is "
                                 f"not a 1-DOF joint")
            if not joint.velocity_upper_limits()[0] > 0:
                raise InputError(f"robot '{name}': {where}.joints: '{joint.name()}' has "
                                 f"a velocity limit of {joint.velocity_upper_limits()[0]:g}"
                                 f" rad/s in the model '{model_file or description.model}'"
                                 f": a limb's joint must move")
            if not joint.position_lower_limits()[0] < joint.position_upper_limits()[0]:
                raise InputError(f"robot '{name}': {where}.joints: '{joint.name()}' has "
                                 f"no range of motion in the model (its limits "
                                 f"[{joint.position_lower_limits()[0]:g}, "
                                 f"{joint.position_upper_limits()[0]:g}] rad)")
        frame_name = _end_frame_name(limb.name, frame)
        if not plant.HasFrameNamed(frame_name, model_instance):
            raise InputError(f"robot '{name}': {where}: frame '{frame_name}' is not in "
                             f"the model")
        end_body = plant.GetFrameByName(frame_name, model_instance).body()
        _check_chain(plant, center, joints, end_body, f"robot '{name}': {where}",
                     set(description.held_joints))
        limbs[limb.name] = Limb(
            name=limb.name,
            joint_names=tuple(j.name() for j in joints),
            end_frame_name=frame_name,
            q_indices=np.array([j.position_start() for j in joints], dtype=int),
            v_indices=np.array([j.velocity_start() for j in joints], dtype=int))
    for joint in description.held_joints:
        require_joint(joint, "held_joints")
    for joint in description.initial_guess:
        require_joint(joint, "initial_guess")
    robot = Robot(plant=plant, model_instance=model_instance, description=description,
                  limbs=limbs, model_file=model_file)
    reach = leg_reach(robot)
    if description.nominal_com_height > reach:
        raise InputError(f"robot '{name}': nominal_com_height = "
                         f"{description.nominal_com_height!r}: beyond the legs' reach "
                         f"({reach:.3f} m: the CoM's distance from the hip plus the "
                         f"leg's links end to end)")
    return robot


def leg_reach(robot: Robot) -> float:
    """An upper bound on the CoM's height above a sole [m], over every posture of the
    legs: by the triangle inequality, the CoM's distance from the leg's first joint
    (in the model's zero posture) plus the lengths of the leg's links, joint to joint
    and on to the sole, end to end; the smaller of the two legs."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    com = plant.CalcCenterOfMassPositionInWorld(context, [robot.model_instance])
    reaches = []
    for leg in robot.legs:
        points = [plant.GetJointByName(joint, robot.model_instance).frame_on_child()
                  .CalcPoseInWorld(context).translation() for joint in leg.joint_names]
        points.append(robot.end_frame(leg.name).CalcPoseInWorld(context).translation())
        chain = sum(np.linalg.norm(b - a) for a, b in zip(points, points[1:]))
        reaches.append(np.linalg.norm(com - points[0]) + chain)
    return float(min(reaches))


def _check_chain(plant, center, joints, end_body, where: str,
                 held_joints: set[str] = frozenset()) -> None:
    """The joints must lead, in order, from the body center to the end frame's body
    (welded links in between are allowed, and held joints before the chain: an arm on
    a waist)."""
    body = end_body
    path = []  # the joints from the end body back to the body center
    while body.index() != center.index():
        joint = _inboard_joint(plant, body)
        if joint is None:
            raise InputError(f"{where}: '{end_body.name()}' is not reached from the body "
                             f"center '{center.name()}'")
        if joint.num_velocities() > 0:
            path.append(joint.name())
        body = joint.parent_body()
    path = path[::-1]  # from the body center outward
    while path and path[0] in held_joints and len(path) > len(joints):
        path.pop(0)
    if path != [j.name() for j in joints]:
        raise InputError(f"{where}.joints: {[j.name() for j in joints]} is not the chain "
                         f"from '{center.name()}' to '{end_body.name()}' "
                         f"({path})")


def _inboard_joint(plant, body):
    for index in plant.GetJointIndices(body.model_instance()):
        joint = plant.get_joint(index)
        if joint.child_body().index() == body.index():
            return joint
    return None


def model_file_label(model_file: str) -> str:
    """The model file relative to the folder that holds models/ when it is bundled (as
    log.npz and metrics.json record it), else its absolute path."""
    path = Path(model_file).resolve()
    try:
        return path.relative_to(models_dir().parent).as_posix()
    except ValueError:
        return str(path)


def make_robot_plant(description: RobotDescription, time_step: float = 0.0
                     ) -> tuple[MultibodyPlant, Robot]:
    """A finalized plant holding only the robot, without SceneGraph (kinematics use)."""
    plant = MultibodyPlant(time_step)
    instance, model_file = add_robot(plant, description)
    finalize(plant, description)
    return plant, make_robot(plant, instance, description, model_file)


def finalize(plant: MultibodyPlant, description: RobotDescription) -> None:
    """plant.Finalize(), with Drake's refusal of the model (a kinematic loop, a body
    on two parents) as an InputError naming the model."""
    from drake_walk.robots.model_loading import drake_error_line

    try:
        plant.Finalize()
    except RuntimeError as e:
        raise InputError(f"robot '{description.name}': model = '{description.model}': "
                         f"Drake cannot build the robot: {drake_error_line(e)}"
                         ) from None
