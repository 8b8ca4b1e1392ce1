"""What a robot description must hold for a walk, checked on its model before any run.

`check_robot(description, gait)` loads the description's model (with its geometry),
finds the standing posture and measures what decides whether the robot can walk at
all: its frames against the convention (x forward, y left, z up: "forward" is the way
the knees bend, "left" the side of the first leg's hip, "up" from the soles to the
hips), every collision body that would stand below the sole plane, the joint torques
of a static stance on two feet and on one against the model's effort limits, the legs'
joint-limit margins, and the conditioning of the resolver's base-leg problem (the
three CoM rows of Eq. 27 over the body center's angular velocity, NOTES.md). Each
figure is a row of the report; each one that would make the robot fall for a reason
known before simulating is a `Problem` naming the description's field and what to
write instead. `drake-walk robots check` prints the report; `walk` and `dance` refuse a
robot with problems before simulating (drake_walk.runs.preflight).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from pydrake.geometry import (Box, Capsule, Convex, Cylinder, Ellipsoid, Mesh, Sphere)
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import DiagramBuilder

from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GRAVITY, GaitParameters
from drake_walk.kinematics.com_jacobian import (
    SINGULAR_VALUE_THRESHOLD, JointVelocity, LimbVelocity, body_kinematics,
    com_jacobian_with_embedded_motion)
from drake_walk.robots.description import RobotDescription
from drake_walk.robots.posture import nominal_posture
from drake_walk.robots.robot import SOLE_SPHERE_PREFIX, add_robot, finalize, make_robot

# A frame whose axis is further than this from the convention's is refused: the
# nominal posture holds the body center upright and the soles flat with x along the
# walk, so a frame off by more turns the legs against their joints.
MAX_FRAME_ANGLE = math.radians(5.0)
# A collision geometry whose lowest point stands this far below the sole plane in the
# standing posture is what the robot stands on, instead of its soles.
MAX_DEPTH_BELOW_SOLE = 1e-3  # [m]
# The foot's own collision geometry (a sole without corner spheres) must reach the sole
# plane to within this, or the robot stands on nothing there.
MAX_SOLE_GAP = 2e-3  # [m]
# A leg joint may need at most this share of its effort limit in the quasi-static
# stances (standing; single support with the ZMP at the sole's center): the bundled
# robots need 0.26 (humanoid) to 0.58 (JVRC-1's knee) of it, and their 10-step walks'
# servo peaks reach 1.1 to 1.8 times that (0.28 to 0.68 of the limit, docs/robots.md);
# beyond 0.7 a walk's peak would meet the limit, where the servo can no longer follow.
MAX_STATIC_TORQUE_SHARE = 0.7
# A leg joint closer than this to a limit in the standing posture cannot move on that
# side: the resolver's leg Jacobian loses that direction at the first step.
MIN_LIMIT_MARGIN = 0.02  # [rad]


@dataclass
class Problem:
    """One thing a description gets wrong: the field, and what to write instead."""

    field: str
    message: str

    def line(self) -> str:
        return f"{self.field}: {self.message}"


@dataclass
class RobotCheck:
    """The rows of the report (label, value) and the problems found."""

    name: str
    rows: list[tuple[str, str]] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)
    figures: dict = field(default_factory=dict)  # the numbers, for tests and studies

    def table(self) -> str:
        width = max(len(label) for label, _ in self.rows) if self.rows else 0
        lines = [f"robot '{self.name}'"]
        lines += [f"  {label.ljust(width)}  {value}" for label, value in self.rows]
        return "\n".join(lines)


@dataclass
class LoadedRobot:
    """A description's robot in a finalized plant that has its geometry."""

    robot: object  # drake_walk.robots.Robot
    scene_graph: object


def load_with_geometry(description: RobotDescription) -> LoadedRobot:
    """The described robot alone in a finalized plant with a SceneGraph (so its
    collision geometry can be read)."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    instance, model_file = add_robot(plant, description)
    finalize(plant, description)
    robot = make_robot(plant, instance, description, model_file)
    return LoadedRobot(robot=robot, scene_graph=scene_graph)


# ---------------------------------------------------------------------- the geometry

def lowest_point(shape, X_WG: RigidTransform) -> float:
    """The lowest z [m] in world of a shape posed at X_WG (meshes by their convex
    hull, what point contact uses); +inf for a shape of no extent below (a half
    space is the ground's)."""
    R = X_WG.rotation().matrix()
    z0 = X_WG.translation()[2]
    up = R[2]  # the world z axis in the geometry frame
    if isinstance(shape, Sphere):
        return z0 - shape.radius()
    if isinstance(shape, Ellipsoid):
        a, b, c = shape.a(), shape.b(), shape.c()
        return z0 - math.sqrt((a * up[0]) ** 2 + (b * up[1]) ** 2 + (c * up[2]) ** 2)
    if isinstance(shape, Box):
        half = np.array([shape.width(), shape.depth(), shape.height()]) / 2
        return z0 - float(np.abs(up) @ half)
    if isinstance(shape, Cylinder):
        return (z0 - abs(up[2]) * shape.length() / 2
                - shape.radius() * math.sqrt(max(0.0, 1 - up[2] ** 2)))
    if isinstance(shape, Capsule):
        return z0 - abs(up[2]) * shape.length() / 2 - shape.radius()
    if isinstance(shape, (Mesh, Convex)):
        points = hull_vertices(shape)
        return float(z0 + (points @ up).min())
    return math.inf


def hull_vertices(shape) -> np.ndarray:
    """The vertices (n x 3) of a Mesh's or Convex's convex hull, in its frame, scaled."""
    hull = shape.GetConvexHull()
    return np.array([hull.vertex(i) for i in range(hull.num_vertices())])


def _collision_geometries(loaded: LoadedRobot):
    """(body, geometry id, is the foot's own geometry left out of contact) of every
    collision geometry of the robot."""
    robot = loaded.robot
    plant = robot.plant
    inspector = loaded.scene_graph.model_inspector()
    feet = {}
    for leg, frame in zip(robot.description.legs, robot.sole_frames()):
        if leg.sole.contact_sphere_radius > 0:
            feet[int(frame.body().index())] = leg.name
    for index in plant.GetBodyIndices(robot.model_instance):
        body = plant.get_body(index)
        for geometry in plant.GetCollisionGeometriesForBody(body):
            name = inspector.GetName(geometry)
            corner = SOLE_SPHERE_PREFIX in name
            left_out = int(index) in feet and not corner
            yield body, geometry, left_out


def _geometry_label(inspector, geometry) -> str:
    name = inspector.GetName(geometry)
    return name.split("::")[-1]


# ---------------------------------------------------------------------- the frames

def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v)
    return v / norm if norm > 0 else v


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return math.acos(float(np.clip(np.dot(_unit(a), _unit(b)), -1.0, 1.0)))


@dataclass
class RobotAxes:
    """The robot's own directions, in the body center's frame, with every joint at
    zero: up (from the ankles to the hips), left (from the second leg's hip to the
    first's) and forward (the way the knees bend; left x up where no knee says)."""

    forward: np.ndarray
    left: np.ndarray
    up: np.ndarray
    forward_from_knees: bool


def knee_index(plant, context, leg, left: np.ndarray, sole_frame, body_frame) -> int | None:
    """The knee's place in a leg chain: the joint whose axis is along `left` (a pitch
    joint) farthest from both the hip and the sole; None if the leg has no pitch
    joint between them."""
    hip = _joint_origin(plant, context, leg.joint_names[0], body_frame)
    sole = plant.CalcRelativeTransform(context, body_frame, sole_frame).translation()
    best, best_distance = None, 0.0
    for k, name in enumerate(leg.joint_names):
        joint = plant.GetJointByName(name)
        axis = _joint_axis(plant, context, joint, body_frame)
        if axis is None or abs(np.dot(axis, left)) < 0.9:
            continue
        p = _joint_origin(plant, context, name, body_frame)
        distance = min(np.linalg.norm(p - hip), np.linalg.norm(p - sole))
        if distance > best_distance:
            best, best_distance = k, distance
    return best


def _joint_origin(plant, context, name, frame) -> np.ndarray:
    joint = plant.GetJointByName(name)
    return plant.CalcRelativeTransform(context, frame, joint.frame_on_child()).translation()


def _joint_axis(plant, context, joint, frame) -> np.ndarray | None:
    """A revolute joint's axis in `frame` (None for another kind)."""
    if not hasattr(joint, "revolute_axis"):
        return None
    R = plant.CalcRelativeTransform(context, frame, joint.frame_on_child()).rotation()
    return R.matrix() @ joint.revolute_axis()


def flexion_sign(joint) -> float:
    """+1 or -1: the side of zero where the joint's range is larger (a knee bends
    one way)."""
    lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
    return 1.0 if upper >= -lower else -1.0


def robot_axes(robot) -> RobotAxes:
    """The robot's forward, left and up in its body center frame (see RobotAxes)."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, robot.body_center(), RigidTransform())
    body = robot.body_center_frame()
    hips = [_joint_origin(plant, context, leg.joint_names[0], body) for leg in robot.legs]
    ankles = [_joint_origin(plant, context, leg.joint_names[-1], body)
              for leg in robot.legs]
    up = _unit(np.mean(hips, axis=0) - np.mean(ankles, axis=0))
    left = hips[0] - hips[1]
    left = _unit(left - np.dot(left, up) * up)
    sideways = np.cross(left, up)
    votes = []
    for leg, sole in zip(robot.legs, robot.sole_frames()):
        k = knee_index(plant, context, leg, left, sole, body)
        if k is None:
            continue
        joint = plant.GetJointByName(leg.joint_names[k])
        lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
        if abs(upper + lower) < 0.2 * (upper - lower):
            continue  # a knee that bends both ways as far says nothing of forward
        probe = context.Clone()
        q = plant.GetPositions(probe)
        bend = flexion_sign(joint) * min(0.3, max(abs(lower), abs(upper)))
        q[joint.position_start()] = bend
        plant.SetPositions(probe, q)
        moved = (plant.CalcRelativeTransform(probe, body, sole).translation()
                 - plant.CalcRelativeTransform(context, body, sole).translation())
        # A knee bends so that the sole goes back: forward is the other way.
        votes.append(-np.dot(moved, sideways))
    from_knees = bool(votes) and all(v != 0 for v in votes) and \
        len({np.sign(v) for v in votes}) == 1
    forward = sideways * (np.sign(votes[0]) if from_knees else 1.0)
    return RobotAxes(forward=forward, left=left, up=up, forward_from_knees=from_knees)


def _axis_angles(R_BF: np.ndarray, axes: RobotAxes) -> np.ndarray:
    """The angles [rad] of a frame's x, y, z (columns of R_BF) from forward, left, up."""
    return np.array([_angle(R_BF[:, 0], axes.forward), _angle(R_BF[:, 1], axes.left),
                     _angle(R_BF[:, 2], axes.up)])


def _axes_text(angles: np.ndarray) -> str:
    return ", ".join(f"{name} {math.degrees(a):.1f} deg" for name, a in
                     zip(("x-forward", "y-left", "z-up"), angles))


def conventional_rotation(axes: RobotAxes) -> np.ndarray:
    """R_B,C: the convention's frame (x forward, y left, z up) in the body frame."""
    x = axes.forward
    z = _unit(axes.up - np.dot(axes.up, x) * x)
    return np.column_stack([x, np.cross(z, x), z])


# ---------------------------------------------------------------------- the postures

def support_torques(robot, q: np.ndarray, stance: list[int],
                    com_acceleration=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The actuation [N m] (per velocity of the plant) that holds posture q while the
    whole robot accelerates with `com_acceleration` [m/s^2] and the ground pushes on
    the soles of the `stance` legs only: each body then feels gravity less that
    acceleration, a uniform field whose generalized force is m J_com^T (g - cddot); the
    soles' wrenches balance it on the floating base (least squares over both soles in
    double support, exact in single), and tau = -(tau_field + J^T W)."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    world = plant.world_frame()
    J_com = plant.CalcJacobianCenterOfMassTranslationalVelocity(
        context, JacobianWrtVariable.kV, world, world)
    field_ = plant.gravity_field().gravity_vector() - np.asarray(com_acceleration)
    tau_field = plant.CalcTotalMass(context) * J_com.T @ field_
    J = np.vstack([plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, robot.sole_frames()[i], np.zeros(3), world,
        world) for i in stance])
    base = robot.floating_v_indices()
    wrenches = np.linalg.lstsq(J[:, base].T, -tau_field[base], rcond=None)[0]
    return -(tau_field + J.T @ wrenches)


def effort_limits_by_velocity(plant) -> np.ndarray:
    """Each velocity's actuator effort limit [N m] (inf where there is none)."""
    from pydrake.multibody.tree import JointActuatorIndex

    limits = np.full(plant.num_velocities(), np.inf)
    for k in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(JointActuatorIndex(k))
        limits[actuator.joint().velocity_start()] = actuator.effort_limit()
    return limits


def resolver_conditioning(robot, q: np.ndarray) -> list[tuple[float, float]]:
    """Per leg as the base limb at posture q: (smallest singular value, condition
    number) of the resolver's square problem, the CoM rows of J_emc (Eq. 27) over the
    body center's angular velocity rows (NOTES.md), the other leg planted and the arms
    moving in joint space."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    kin = body_kinematics(robot, context)
    out = []
    for base in (leg.name for leg in robot.legs):
        motions = {}
        for name, limb in robot.limbs.items():
            if name == base:
                continue
            is_leg = name in [leg.name for leg in robot.legs]
            motions[name] = (LimbVelocity(np.zeros(6)) if is_leg
                             else JointVelocity(np.zeros(len(limb.v_indices))))
        J_emc, _ = com_jacobian_with_embedded_motion(kin, base, motions)
        A = np.vstack([J_emc, -kin.limbs[base].jacobian[3:]])
        s = np.linalg.svd(A, compute_uv=False)
        out.append((float(s.min()), float(s.max() / max(s.min(), 1e-300))))
    return out


# ---------------------------------------------------------------------- the check

def _sole_field(description, i: int) -> str:
    return f"legs[{i}].sole"


def _rpy_text(R: np.ndarray) -> str:
    rpy = RollPitchYaw(RotationMatrix(R)).vector()
    rpy = np.where(np.abs(rpy) < 1e-9, 0.0, rpy)
    return "[" + ", ".join(f"{x:.4f}" for x in rpy) + "]"


def check_robot(description: RobotDescription, gait: GaitParameters | None = None,
                loaded: LoadedRobot | None = None) -> RobotCheck:
    """The report on a description (see the module docstring), for `gait` (default:
    the description's own). InputError for a description that does not load (a name
    the model lacks: drake_walk.robots.make_robot)."""
    gait = gait if gait is not None else description.gait
    loaded = loaded if loaded is not None else load_with_geometry(description)
    robot = loaded.robot
    plant = robot.plant
    report = RobotCheck(name=description.name)
    rows, problems, figures = report.rows, report.problems, report.figures
    context = plant.CreateDefaultContext()
    mass = float(plant.CalcTotalMass(context))
    figures["mass_kg"] = mass
    rows.append(("mass", f"{mass:.2f} kg"))
    figures["leg_length_m"] = robot.leg_length()
    rows.append(("leg length (hip to ankle, joints at zero)", f"{robot.leg_length():.3f} m"))
    for i, leg in enumerate(description.legs):
        rows.append((f"sole {leg.name}", f"{leg.sole.length:.3f} x {leg.sole.width:.3f} m"
                     + (f", corner spheres r {leg.sole.contact_sphere_radius:g} m"
                        if leg.sole.contact_sphere_radius > 0 else
                        ", the foot's own geometry")))

    _check_frames(robot, description, report)
    if any(p.field in ("body_center", "legs") for p in problems):
        return report  # every posture below would be built on the wrong axes

    try:
        q0 = nominal_posture(robot, gait.com_height, gait.half_step_width)
    except RuntimeError:
        problems.append(Problem(
            "gait.com_height",
            f"{gait.com_height!r} with gait.half_step_width = {gait.half_step_width!r}:"
            f" no posture with the joints inside their limits stands the CoM there "
            f"with the soles flat (the legs reach {figures['leg_length_m']:.3f} m hip "
            f"to ankle); write a lower com_height"))
        return report
    figures["com_height_m"] = gait.com_height
    rows.append(("CoM height (standing posture)", f"{gait.com_height:.3f} m"))
    _check_ground(loaded, q0, report)
    _check_torques(robot, q0, gait, report)
    _check_limits(robot, q0, report)
    conditioning = resolver_conditioning(robot, q0)
    figures["resolver_min_singular_value"] = min(s for s, _ in conditioning)
    for leg, (smallest, condition) in zip(description.legs, conditioning):
        rows.append((f"resolver on {leg.name}",
                     f"smallest singular value {smallest:.3g}, condition {condition:.3g}"))
        if smallest < SINGULAR_VALUE_THRESHOLD:
            problems.append(Problem(
                "gait.com_height",
                f"{gait.com_height!r}: with {leg.name} as the base leg the resolver's "
                f"problem is singular in the standing posture (smallest singular value "
                f"{smallest:.2g} < {SINGULAR_VALUE_THRESHOLD:g}: the knee is "
                f"stretched); write a lower com_height"))
    return report


def _check_frames(robot, description, report: RobotCheck) -> None:
    plant = robot.plant
    axes = robot_axes(robot)
    rows, problems = report.rows, report.problems
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, robot.body_center(), RigidTransform())
    body = robot.body_center_frame()
    identity = np.eye(3)
    angles = _axis_angles(identity, axes)
    report.figures["body_center_axes_deg"] = np.degrees(angles).tolist()
    source = "the knees" if axes.forward_from_knees else "the hips and soles"
    rows.append((f"body center '{description.body_center}' axes",
                 _axes_text(angles) + f" (forward from {source})"))
    # Legs listed right, then left: the first hip is on the right of the knees' forward.
    if axes.forward_from_knees and np.dot(np.cross(axes.left, axes.up), axes.forward) < 0:
        problems.append(Problem("legs", f"legs[0] '{description.legs[0].name}' is the "
                                        f"right leg (the knees bend the other way): list "
                                        f"the left leg first, then the right"))
        return
    if angles.max() > MAX_FRAME_ANGLE:
        worst = ("x", "y", "z")[int(np.argmax(angles))]
        problems.append(Problem(
            "body_center",
            f"'{description.body_center}': its frame's {worst} axis is "
            f"{math.degrees(angles.max()):.0f} deg from the convention (x forward, the "
            f"way the knees bend; y left; z up): {_axes_text(angles)}. drake-walk holds "
            f"this frame upright and walks along its x: give the model a root link whose "
            f"frame is x forward, y left, z up (e.g. a new root link joined to "
            f"'{description.body_center}' by a fixed joint with rpy "
            f"{_rpy_text(conventional_rotation(axes).T)}), and name it here (drake-walk "
            f"robots new writes such a model for a URDF)"))
        return
    R_BC = conventional_rotation(axes)
    for i, (leg, sole) in enumerate(zip(description.legs, robot.sole_frames())):
        R_BS = plant.CalcRelativeTransform(context, body, sole).rotation().matrix()
        sole_angles = _axis_angles(R_BS, axes)
        report.figures[f"sole_{i}_axes_deg"] = np.degrees(sole_angles).tolist()
        rows.append((f"sole frame {leg.name} axes", _axes_text(sole_angles)))
        if sole_angles.max() > MAX_FRAME_ANGLE:
            foot = sole.body()
            R_BF = plant.CalcRelativeTransform(context, body, foot.body_frame()
                                               ).rotation().matrix()
            R_FS_wanted = R_BF.T @ R_BC
            position = sole.GetFixedPoseInBodyFrame().translation()
            worst = ("x", "y", "z")[int(np.argmax(sole_angles))]
            problems.append(Problem(
                _sole_field(description, i),
                f"its frame's {worst} axis is {math.degrees(sole_angles.max()):.0f} deg "
                f"from the convention ({_axes_text(sole_angles)}); write {{body: "
                f"{foot.name()}, position: [{', '.join(f'{x:.4f}' for x in position)}], "
                f"rpy: {_rpy_text(R_FS_wanted)}}} (x forward, y left, z up)"))


def _check_ground(loaded: LoadedRobot, q0: np.ndarray, report: RobotCheck) -> None:
    robot = loaded.robot
    plant = robot.plant
    inspector = loaded.scene_graph.model_inspector()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    description = robot.description
    foot_leg = {int(frame.body().index()): i for i, frame in enumerate(robot.sole_frames())}
    lowest_other = (math.inf, "")
    foot_lowest = {}
    below = []
    for body, geometry, left_out in _collision_geometries(loaded):
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        z = lowest_point(inspector.GetShape(geometry),
                         X_WB @ inspector.GetPoseInFrame(geometry))
        name = inspector.GetName(geometry)
        if int(body.index()) in foot_leg and SOLE_SPHERE_PREFIX not in name:
            i = foot_leg[int(body.index())]
            foot_lowest[i] = min(foot_lowest.get(i, math.inf), z)
        if left_out or SOLE_SPHERE_PREFIX in name:
            continue
        if int(body.index()) not in foot_leg and z < lowest_other[0]:
            lowest_other = (z, f"{body.name()} ({_geometry_label(inspector, geometry)})")
        if z < -MAX_DEPTH_BELOW_SOLE:
            below.append((z, body, geometry))
    if math.isfinite(lowest_other[0]):
        rows_value = f"{lowest_other[0] * 1000:.1f} mm: {lowest_other[1]}"
    else:
        rows_value = "none"
    report.rows.append(("lowest collision body but the soles, above the sole plane",
                        rows_value))
    for z, body, geometry in sorted(below, key=lambda item: item[0]):
        i = foot_leg.get(int(body.index()))
        near = i if i is not None else _nearest_leg(robot, context, body)
        report.problems.append(Problem(
            _sole_field(description, near),
            f"collision geometry '{_geometry_label(inspector, geometry)}' of body "
            f"'{body.name()}' is {-z * 1000:.1f} mm below the sole plane in the "
            f"standing posture: the robot would stand on it, not on its sole; move the "
            f"sole frame down {-z * 1000:.1f} mm to the lowest collision face (position "
            f"z), or take the geometry out of the model"))
    for i, leg in enumerate(description.legs):
        if leg.sole.contact_sphere_radius > 0:
            continue
        z = foot_lowest.get(i, math.inf)
        if not z <= MAX_SOLE_GAP:
            gap = "no collision geometry" if math.isinf(z) else \
                f"its lowest collision point {z * 1000:.1f} mm above the sole plane"
            report.problems.append(Problem(
                f"{_sole_field(description, i)}.contact_sphere_radius",
                f"0 (the foot's own geometry is the sole) but the foot has {gap}; write "
                f"contact_sphere_radius: 0.005 (corner spheres on the sole rectangle)"))


def _nearest_leg(robot, context, body) -> int:
    plant = robot.plant
    p = plant.EvalBodyPoseInWorld(context, body).translation()
    distances = [np.linalg.norm(sole.CalcPoseInWorld(context).translation() - p)
                 for sole in robot.sole_frames()]
    return int(np.argmin(distances))


def _check_torques(robot, q0: np.ndarray, gait: GaitParameters,
                   report: RobotCheck) -> None:
    plant = robot.plant
    limits = effort_limits_by_velocity(plant)
    leg_v = np.concatenate([leg.v_indices for leg in robot.legs])
    names = {int(plant.get_joint(j).velocity_start()): plant.get_joint(j).name()
             for j in plant.GetJointIndices(robot.model_instance)
             if plant.get_joint(j).num_velocities() == 1}
    cases = [("standing on both soles", support_torques(robot, q0, [0, 1]))]
    # Single support as the plan makes it: the ZMP at the stance sole's center, the
    # CoM between the feet (the standing posture), so the rolling sphere accelerates
    # it away from the sole at omega_n^2 (c - p) (Eq. 1-2).
    omega_squared = GRAVITY / gait.com_height
    for i, leg in enumerate(robot.legs):
        zmp_y = gait.half_step_width if i == 0 else -gait.half_step_width
        cases.append((f"single support on {leg.name}", support_torques(
            robot, q0, [i], (0.0, -omega_squared * zmp_y, 0.0))))
    worst_share = 0.0
    over = {}  # velocity index -> (share, torque, stance): each joint's worst stance
    for label, tau in cases:
        share = np.abs(tau[leg_v]) / limits[leg_v]
        k = int(np.argmax(share))
        v = int(leg_v[k])
        worst_share = max(worst_share, float(share[k]))
        report.rows.append((
            f"torque, {label}",
            f"worst {names[v]} {abs(tau[v]):.1f} of {limits[v]:.1f} N m "
            f"({100 * share[k]:.0f} %, margin {100 * (1 - share[k]):.0f} %)"))
        for j, v in enumerate(leg_v):
            if share[j] > MAX_STATIC_TORQUE_SHARE and share[j] > over.get(int(v), (0,))[0]:
                over[int(v)] = (float(share[j]), float(abs(tau[v])), label)
    for v, (s, torque, label) in sorted(over.items(), key=lambda item: -item[1][0]):
        report.problems.append(Problem(
            f"model: joint '{names[v]}'",
            f"{label} needs {torque:.1f} N m, {100 * s:.0f} % of its effort limit "
            f"{limits[v]:.1f} N m (at most {100 * MAX_STATIC_TORQUE_SHARE:.0f} %: "
            f"walking adds the dynamic torques); the model's <limit effort> must be at "
            f"least {torque / MAX_STATIC_TORQUE_SHARE:.1f}, or write a higher "
            f"gait.com_height (straighter knees need less)"))
    report.figures["static_torque_share"] = worst_share


def _check_limits(robot, q0: np.ndarray, report: RobotCheck) -> None:
    plant = robot.plant
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    worst = (math.inf, "")
    for i, leg in enumerate(robot.legs):
        for name, k in zip(leg.joint_names, leg.q_indices):
            margin = min(q0[k] - lower[k], upper[k] - q0[k])
            if margin < worst[0]:
                worst = (float(margin), name)
            if margin < MIN_LIMIT_MARGIN:
                side = "lower" if q0[k] - lower[k] < upper[k] - q0[k] else "upper"
                report.problems.append(Problem(
                    f"legs[{i}].joints",
                    f"joint '{name}' stands {margin:.3f} rad from its {side} limit "
                    f"({lower[k]:.3f}, {upper[k]:.3f}) in the standing posture (q = "
                    f"{q0[k]:.3f}); write a gait.com_height or half_step_width that "
                    f"leaves it room, or check the joint's limits in the model"))
    report.figures["leg_limit_margin_rad"] = worst[0]
    report.rows.append(("leg joint-limit margin, standing", f"{worst[0]:.3f} rad "
                                                            f"({worst[1]})"))
    knees = []
    axes = robot_axes(robot)
    zero = plant.CreateDefaultContext()  # the knee is found with every joint at zero
    for leg in robot.legs:
        k = knee_index(plant, zero, leg, axes.left, robot.end_frame(leg.name),
                       robot.body_center_frame())
        if k is not None:
            knees.append(f"{leg.joint_names[k]} {q0[leg.q_indices[k]]:.3f} rad")
    if knees:
        report.rows.append(("knees, standing", ", ".join(knees)))


def problems_line(report: RobotCheck) -> str:
    """The problems as one line (what walk and dance print when they refuse)."""
    first = report.problems[0].line()
    more = len(report.problems) - 1
    tail = f" (and {more} more: drake-walk robots check)" if more else ""
    return f"robot '{report.name}': {first}{tail}"


def check_or_refuse(description: RobotDescription, gait: GaitParameters) -> None:
    """InputError with the first problem `check_robot` finds (the walk's and the
    dance's preflight)."""
    report = check_robot(description, gait)
    if report.problems:
        raise InputError(problems_line(report))


__all__ = ["Problem", "RobotCheck", "check_robot", "check_or_refuse", "problems_line",
           "robot_axes", "lowest_point", "support_torques",
           "MAX_STATIC_TORQUE_SHARE"]
