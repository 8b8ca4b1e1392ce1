"""A robot description drafted from a URDF or SDF model alone (`drake-walk robots new`).

What a hand-written description holds (drake_walk.robots.description), found on the
model with every joint at zero:

- the body center: the model's floating base;
- the legs: the two lowest bodies on chains that part at the body center (or at a
  waist), each leg the last 6 joints of its chain to the foot, the shallowest body of
  the leg whose collision geometry reaches the leg's lowest point;
- the robot's directions: up from the ankles to the hips, forward the way the knees
  bend, left = up x forward (which leg is left follows from it);
- each sole: the lowest face of the foot's collision geometry (points within
  `SOLE_FACE_TOLERANCE` of the lowest), its rectangle along forward and left, the frame
  at its center turned x forward, y left, z up by an explicit rpy;
- the arms: the two chains that end farthest to each side, cut where the hand branches
  into fingers or after 7 joints; the rest (waist, head, grippers, fingers, couplers)
  held at zero (or the nearest limit);
- the standing posture: the paper's CoM height ratio (the paper's robot stands with
  its CoM at 0.913 of its straight-leg height), solved by the posture's IK from knees
  bent the way they bend;
- the gait from the leg and the sole, the servo gains from the mass, a small dance on
  the arms' pitch joints.

Every number goes into the file with a comment saying where it came from. A model
that cannot walk this way (no floating base, fewer than two legs, a leg of fewer than
6 joints, no collision geometry under a foot) is an InputError of one line naming
what is missing and where it was looked for.
"""

import importlib.metadata
import math
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.geometry import Box, Capsule, Convex, Cylinder, Ellipsoid, Mesh, Sphere
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_walk.common.errors import InputError
from drake_walk.common.paths import MODELS_PACKAGE_NAME, models_dir
from drake_walk.robots.checks import hull_vertices
from drake_walk.robots.model_loading import (
    PackageSpec, drake_error_line, load_model, model_path, read_model_text,
    register_package, resolve_package_folder)

# The paper's robot (the bundled humanoid's model) stands at c_z = 0.687 m with its
# CoM 0.7526 m above the soles when its legs are straight: the knees bend to 0.913.
PAPER_COM_HEIGHT = 0.687  # [m]
PAPER_COM_HEIGHT_RATIO = 0.687 / 0.7526
PAPER_STEP_PERIOD = 1.0  # [s], T at c_z = 0.687 m
PAPER_DOUBLE_SUPPORT_SHARE = 0.1  # t_d / T
# The bundled robots' half steps are 0.40 to 0.50 of their sole's length; the smaller.
HALF_STEP_PER_SOLE_LENGTH = 0.4
MAX_HALF_STEP_PER_LEG = 0.15  # the paper's 0.1 m on its 0.67 m leg
# Feet apart by at least this beyond the soles (preflight wants 0.01 m).
MIN_FEET_GAP = 0.04  # [m]
# Servo gains per kilogram of robot: the bundled robots' legs have 295 to 554 N m/rad
# per kg; the arms and the joints of no limb hold little mass of their own.
LEG_KP_PER_KG, LEG_KD_PER_KP = 400.0, 1 / 60
ARM_KP_PER_KG, ARM_KD_PER_KP = 10.0, 1 / 30
HELD_KP_PER_KG, HELD_KD_PER_KP = 30.0, 1 / 50
LEG_JOINTS = 6
MAX_FOOT_GAP = 0.02  # [m], one foot's lowest collision point above the other's
SECOND_FOOT_DEPTH = 0.75  # the second foot's depth below the body center, of the first's
MAX_ARM_JOINTS = 7
MIN_ARM_JOINTS = 3
MIN_ARM_OFFSET = 0.02  # [m], an arm's end to the side of the body center
MAX_FRAME_ANGLE_DEG = 5.0  # drake_walk.robots.checks.MAX_FRAME_ANGLE
SOLE_FACE_TOLERANCE = 2e-3  # [m]: collision points this close to the lowest are the sole
MAX_SOLE_TILT = 8.0  # [deg], the sole's face from the body's up with the joints at zero
CONTACT_SPHERE_RADIUS = 0.005  # [m], what the bundled real models' soles use
KNEE_GUESS = 0.6  # [rad], the IK's start: from straight knees it stalls
# Where the paper's knee bend asks too much of a robot's joints: the straighter stances
# tried in turn (the bundled descriptions stand at 0.953 to 0.962).
STRAIGHTER_RATIOS = (0.925, 0.94, 0.955)
DANCE_AMPLITUDE = 0.25  # [rad], half the swing of a dance wave
DANCE_PERIOD = 2.0  # [s]


@dataclass
class Line:
    """One line of the drafted YAML: text and the comment saying where it came from."""
    text: str
    comment: str = ""


@dataclass
class Draft:
    """The drafted description as YAML text, its figures, and the model with a root
    link turned x forward if it needed one (its text, else "")."""
    text: str
    figures: dict = field(default_factory=dict)
    derived_model: str = ""


# --------------------------------------------------------------------------- packages

_PACKAGE_URL = re.compile(r"package://([^/\"'\s<>]+)/([^\"'\s<>]+)")


def parse_package_options(options: list[str]) -> list[PackageSpec]:
    """`--package NAME=FOLDER` options as package specs (InputError naming a bad one)."""
    specs = []
    for option in options:
        name, sep, folder = option.partition("=")
        if not sep or not name or not folder:
            raise InputError(f"--package {option!r}: write NAME=FOLDER (the package:// "
                             f"name and the folder that holds it)")
        if not Path(folder).expanduser().is_dir():
            raise InputError(f"--package {option!r}: {folder} is not a folder")
        specs.append(PackageSpec(name=name, folder=str(Path(folder).expanduser().resolve())))
    return specs


def find_installed_package(name: str, relative_path: str) -> PackageSpec | None:
    """The installed Python distribution holding `package://name/relative_path`: a
    file of its list ending in `name/relative_path`; None if no distribution has it."""
    suffix = f"{name}/{relative_path}"
    for distribution in importlib.metadata.distributions():
        for file in distribution.files or ():
            text = str(file)
            if text == suffix or text.endswith("/" + suffix):
                path = text[:-len(relative_path) - 1]
                return PackageSpec(name=name, distribution=distribution.metadata["Name"],
                                   path=path)
    return None


def model_packages(text: str, given: list[PackageSpec]) -> tuple[list[PackageSpec], list[str]]:
    """The packages the model's text names (given ones first, the others found among the
    installed distributions) and a note per package found."""
    specs = list(given)
    known = {spec.name for spec in specs} | {MODELS_PACKAGE_NAME}
    notes = []
    for name, rest in _PACKAGE_URL.findall(text):
        if name in known:
            continue
        spec = find_installed_package(name, rest)
        known.add(name)
        if spec is None:
            notes.append(f"package '{name}': in no installed Python distribution "
                         f"(looked for a file ending in {name}/{rest}); give --package "
                         f"{name}=FOLDER")
            continue
        specs.append(spec)
        notes.append(f"package '{name}': found in the distribution '{spec.distribution}'")
    return specs, notes


# ----------------------------------------------------------------------- the model tree

@dataclass
class Tree:
    plant: object
    scene_graph: object
    instance: object
    center: object  # the floating body
    parent_joint: dict  # body index -> the joint whose child it is
    children: dict  # body index -> child body indices

    def path(self, body) -> list:
        """The movable joints from the body center to `body`, outward."""
        joints = []
        index = int(body.index())
        while index != int(self.center.index()):
            joint = self.parent_joint[index]
            if joint.num_velocities() > 0:
                joints.append(joint)
            index = int(joint.parent_body().index())
        return joints[::-1]

    def subtree(self, body, welded_only: bool = False) -> list:
        out, stack = [], [int(body.index())]
        while stack:
            index = stack.pop()
            out.append(self.plant.get_body(_body_index(index)))
            for child in self.children.get(index, []):
                if welded_only and self.parent_joint[child].num_velocities() > 0:
                    continue
                stack.append(child)
        return out


def _body_index(index: int):
    from pydrake.multibody.tree import BodyIndex
    return BodyIndex(index)


def _load_tree(model_file: str, packages: list[PackageSpec]) -> Tree:
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    parser = Parser(plant)
    package_map = parser.package_map()
    if not package_map.Contains(MODELS_PACKAGE_NAME):
        package_map.AddPackageXml(str(models_dir() / "package.xml"))
    for spec in packages:
        try:
            register_package(package_map, spec.name, resolve_package_folder(spec))
        except ValueError as e:
            raise InputError(f"--package: {e}") from None
    try:
        instance, _ = load_model(plant, model_file, parser=parser)
    except (ValueError, OSError) as e:
        raise InputError(f"{model_file}: {e}") from None
    try:
        plant.Finalize()
    except RuntimeError as e:
        raise InputError(f"{model_file}: Drake cannot build the robot: "
                         f"{drake_error_line(e)}") from None
    floating = [plant.get_body(i) for i in plant.GetFloatingBaseBodies()
                if plant.get_body(i).model_instance() == instance]
    parent_joint, children = {}, {}
    for j in plant.GetJointIndices(instance):
        joint = plant.get_joint(j)
        parent_joint[int(joint.child_body().index())] = joint
        children.setdefault(int(joint.parent_body().index()), []).append(
            int(joint.child_body().index()))
    if not floating:
        welded = [plant.get_joint(j) for j in plant.GetJointIndices(instance)
                  if plant.get_joint(j).parent_body().index() == plant.world_body().index()]
        where = (f"its root link '{welded[0].child_body().name()}' is joined to the "
                 f"world by joint '{welded[0].name()}'" if welded else
                 "no link of it is free")
        raise InputError(f"{model_file}: no floating base: {where} (looked for a root "
                         f"link without a parent joint); remove the joint to the world")
    return Tree(plant=plant, scene_graph=scene_graph, instance=instance,
                center=floating[0], parent_joint=parent_joint, children=children)


def _collision_points(tree: Tree, context, body) -> np.ndarray:
    """Points (n x 3, world) whose lowest ones are the lowest of the body's collision
    geometry: a box's corners, a sphere's bottom, a mesh's hull vertices, rims."""
    plant, inspector = tree.plant, tree.scene_graph.model_inspector()
    X_WB = plant.EvalBodyPoseInWorld(context, body)
    points = []
    for geometry in plant.GetCollisionGeometriesForBody(body):
        shape = inspector.GetShape(geometry)
        X_WG = X_WB @ inspector.GetPoseInFrame(geometry)
        R, p = X_WG.rotation().matrix(), X_WG.translation()
        local = None
        if isinstance(shape, Box):
            h = np.array([shape.width(), shape.depth(), shape.height()]) / 2
            local = np.array([[sx * h[0], sy * h[1], sz * h[2]] for sx in (-1, 1)
                              for sy in (-1, 1) for sz in (-1, 1)])
        elif isinstance(shape, (Mesh, Convex)):
            local = hull_vertices(shape)
        elif isinstance(shape, (Cylinder, Capsule)):
            r, half = shape.radius(), shape.length() / 2
            angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
            rim = np.column_stack([r * np.cos(angles), r * np.sin(angles),
                                   np.zeros_like(angles)])
            local = np.vstack([rim + [0, 0, half], rim - [0, 0, half]])
            if isinstance(shape, Capsule):
                local = np.vstack([local, [[0, 0, half + r], [0, 0, -half - r]]])
        if local is not None:
            points.append(local @ R.T + p)
            continue
        if isinstance(shape, Sphere):
            points.append((p - [0, 0, shape.radius()])[None, :])
        elif isinstance(shape, Ellipsoid):
            up = R[2]
            depth = math.sqrt(sum((d * u) ** 2 for d, u in
                                  zip((shape.a(), shape.b(), shape.c()), up)))
            points.append((p - [0, 0, depth])[None, :])
    return np.vstack(points) if points else np.zeros((0, 3))


# ----------------------------------------------------------------------- the drafting

def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


def _clip_into_limits(joint, value: float) -> float:
    lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
    if lower <= value <= upper:
        return value
    if math.isfinite(lower) and math.isfinite(upper):
        return 0.5 * (lower + upper) if not lower <= 0 <= upper else min(max(value, lower), upper)
    return min(max(value, lower), upper)


def _round(x: float, digits: int = 4) -> float:
    value = round(float(x), digits)
    return 0.0 if value == 0 else value


def _find_legs(tree: Tree, context, model_file: str):
    """The two legs: (foot body, chain joints, held joints before the chain) each."""
    plant = tree.plant
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(tree.instance)]
    height = {int(b.index()): plant.EvalBodyPoseInWorld(context, b).translation()[2]
              for b in bodies}
    paths = {int(b.index()): tree.path(b) for b in bodies}
    ordered = sorted(bodies, key=lambda b: height[int(b.index())])

    def parted(a, b) -> int:
        """How many joints the paths share, if each goes >= 3 joints on from there."""
        pa, pb = paths[int(a.index())], paths[int(b.index())]
        k = 0
        while k < min(len(pa), len(pb)) and pa[k].index() == pb[k].index():
            k += 1
        return k if len(pa) - k >= 3 and len(pb) - k >= 3 else -1

    first = ordered[0]
    center = height[int(tree.center.index())]
    # A second foot hangs about as low as the first (a hand, some 0.5 of the way).
    deep = center - SECOND_FOOT_DEPTH * (center - height[int(first.index())])
    second = next((b for b in ordered[1:] if height[int(b.index())] <= deep
                   and parted(first, b) >= 0), None)
    if second is None or not paths[int(first.index())]:
        raise InputError(
            f"{model_file}: fewer than two legs reachable from the body center "
            f"'{tree.center.name()}': the lowest body '{first.name()}' has no second "
            f"chain of >= 3 joints parting from its own down to within "
            f"{1 - SECOND_FOOT_DEPTH:.0%} of its depth (looked at all {len(bodies)} "
            f"bodies, joints at zero)")
    shared = parted(first, second)
    legs = []
    for end in (first, second):
        path = paths[int(end.index())]
        start = path[shared].child_body()
        leg_bodies = tree.subtree(start)
        lows = {int(b.index()): _collision_points(tree, context, b) for b in leg_bodies}
        lows = {k: v[:, 2].min() for k, v in lows.items() if len(v)}
        if not lows:
            raise InputError(
                f"{model_file}: no collision geometry under the foot of the leg from "
                f"joint '{path[shared].name()}' (looked at its {len(leg_bodies)} bodies: "
                f"{', '.join(b.name() for b in leg_bodies[:8])}"
                f"{', ...' if len(leg_bodies) > 8 else ''}); give the foot a <collision>")
        legs.append((end, path, shared, leg_bodies, lows))
    bottom = min(min(leg[4].values()) for leg in legs)
    found = []
    for end, path, shared, leg_bodies, lows in legs:
        lowest = min(lows.values())
        if lowest > bottom + MAX_FOOT_GAP:
            raise InputError(
                f"{model_file}: no collision geometry under the foot '{end.name()}': the "
                f"lowest collision point of its leg (from joint '{path[shared].name()}', "
                f"{len(leg_bodies)} bodies) is {lowest - bottom:.3f} m above the other "
                f"foot's; give the foot a <collision>")
        # The foot: the shallowest body of the leg reaching the lowest point.
        candidates = [b for b in leg_bodies if int(b.index()) in lows
                      and lows[int(b.index())] <= lowest + SOLE_FACE_TOLERANCE]
        foot = min(candidates, key=lambda b: len(paths[int(b.index())]))
        chain = paths[int(foot.index())]
        if len(chain) < LEG_JOINTS:
            raise InputError(
                f"{model_file}: the leg to '{foot.name()}' has {len(chain)} joints "
                f"({', '.join(j.name() for j in chain)}): drake-walk needs {LEG_JOINTS} "
                f"per leg (3 at the hip, the knee, 2 at the ankle)")
        for joint in chain:
            if joint.num_velocities() != 1:
                raise InputError(f"{model_file}: joint '{joint.name()}' of the leg to "
                                 f"'{foot.name()}' is not a 1-DOF joint")
        found.append((foot, chain[-LEG_JOINTS:], chain[:-LEG_JOINTS]))
    return found


def _axis(plant, context, joint) -> np.ndarray:
    X = joint.frame_on_child().CalcPoseInWorld(context)
    return X.rotation().matrix() @ joint.revolute_axis()


def _origin(context, joint) -> np.ndarray:
    return joint.frame_on_child().CalcPoseInWorld(context).translation()


def _robot_axes(plant, context, legs):
    """(forward, left, up, knee index per leg, notes) from the legs at zero."""
    hips = [_origin(context, chain[0]) for _, chain, _ in legs]
    ankles = [_origin(context, chain[-1]) for _, chain, _ in legs]
    up = _unit(np.mean(hips, axis=0) - np.mean(ankles, axis=0))
    knees, votes = [], []
    for (foot, chain, _), hip, ankle in zip(legs, hips, ankles):
        best, best_distance = None, -1.0
        for k, joint in enumerate(chain):
            if not hasattr(joint, "revolute_axis"):
                continue
            axis = _axis(plant, context, joint)
            if abs(np.dot(axis, up)) > 0.3:
                continue  # a yaw joint
            p = _origin(context, joint)
            distance = min(np.linalg.norm(p - hip), np.linalg.norm(p - ankle))
            if distance > best_distance:
                best, best_distance = k, distance
        knees.append(best)
        joint = chain[best]
        lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
        sign = 1.0 if upper >= -lower else -1.0
        # The knee bends the ankle back: forward is where the ankle moves from.
        motion = np.cross(_axis(plant, context, joint), ankle - _origin(context, joint))
        votes.append(-sign * motion)
    forward = _unit(np.mean(votes, axis=0))
    forward = _unit(forward - np.dot(forward, up) * up)
    left = np.cross(up, forward)
    return forward, left, up, knees


def _sole_plane(points: np.ndarray, forward, left, up):
    """(up of the sole, its face's points): the foot's lowest face may be tilted from
    the body's up by the legs' zero posture (JVRC-1: 1.5 deg), so the face is the
    flat bottom of largest rectangle among the planes tilted up to MAX_SOLE_TILT
    about forward and left."""
    best = (-1.0, up, points[:0])
    tilts = np.radians(np.arange(-MAX_SOLE_TILT, MAX_SOLE_TILT + 1e-9, 0.5))
    # The least tilt first, and a tilted plane only for a face larger by 1 %: a flat
    # face's area hardly changes with the tilt within the tolerance.
    pairs = sorted(((a, b) for a in tilts for b in tilts),
                   key=lambda t: t[0] ** 2 + t[1] ** 2)
    for a, b in pairs:
        normal = _unit(up + math.tan(a) * forward + math.tan(b) * left)
        heights = points @ normal
        face = points[heights <= heights.min() + SOLE_FACE_TOLERANCE]
        xs, ys = face @ forward, face @ left
        area = (xs.max() - xs.min()) * (ys.max() - ys.min())
        if area > 1.01 * best[0]:
            best = (area, normal, face)
    return best[1], best[2]


def _sole(tree: Tree, context, foot, forward, left, up):
    """(position, rpy, length, width, points) of the sole rectangle on the foot's
    lowest collision face, in the foot's frame; its frame x forward, y left, z up
    (z normal to the face)."""
    plant = tree.plant
    points = np.vstack([_collision_points(tree, context, b)
                        for b in tree.subtree(foot, welded_only=True)])
    normal, face = _sole_plane(points, forward, left, up)
    x = _unit(forward - np.dot(forward, normal) * normal)
    y = np.cross(normal, x)
    xs, ys = face @ x, face @ y
    length, width = xs.max() - xs.min(), ys.max() - ys.min()
    center = ((xs.max() + xs.min()) / 2 * x + (ys.max() + ys.min()) / 2 * y
              + (points @ normal).min() * normal)
    X_WF = plant.EvalBodyPoseInWorld(context, foot)
    R_WS = np.column_stack([x, y, normal])
    position = X_WF.inverse().multiply(center)
    R_FS = X_WF.rotation().matrix().T @ R_WS
    rpy = RollPitchYaw(RotationMatrix(R_FS)).vector()
    return position, rpy, length, width, len(face)


def _find_arms(tree: Tree, context, legs, left, up):
    """The arms: (chain joints, hand body) for the left, then the right one (or none)."""
    plant = tree.plant
    leg_bodies = set()
    for foot, chain, before in legs:
        start = (before or chain)[0].child_body()
        leg_bodies |= {int(b.index()) for b in tree.subtree(start)}
    leaves = [plant.get_body(i) for i in plant.GetBodyIndices(tree.instance)
              if int(i) not in leg_bodies and not tree.children.get(int(i))]
    center = plant.EvalBodyPoseInWorld(context, tree.center).translation()
    candidates = []
    for leaf in leaves:
        path = tree.path(leaf)
        if len(path) < MIN_ARM_JOINTS:
            continue
        side = np.dot(plant.EvalBodyPoseInWorld(context, leaf).translation() - center, left)
        candidates.append((side, path, leaf))
    if not candidates:
        return []
    # Per side, the longest chain (a hand's), then the farthest out: a sensor frame
    # welded to the shoulder ends a shorter one.
    lefts = [c for c in candidates if c[0] > MIN_ARM_OFFSET]
    rights = [c for c in candidates if c[0] < -MIN_ARM_OFFSET]
    if not lefts or not rights:
        return []
    left_arm = max(lefts, key=lambda c: (len(c[1]), c[0]))
    right_arm = max(rights, key=lambda c: (len(c[1]), -c[0]))
    shared = 0
    while (shared < min(len(left_arm[1]), len(right_arm[1]))
           and left_arm[1][shared].index() == right_arm[1][shared].index()):
        shared += 1
    arms = []
    for _, path, _ in (left_arm, right_arm):
        chain = []
        for joint in path[shared:]:
            if joint.num_velocities() != 1 or not hasattr(joint, "revolute_axis"):
                break
            chain.append(joint)
            body = joint.child_body()
            moving_children = [c for c in tree.children.get(int(body.index()), [])
                               if any(tree.parent_joint[int(b.index())].num_velocities()
                                      for b in tree.subtree(plant.get_body(_body_index(c))))]
            if len(chain) == MAX_ARM_JOINTS or len(moving_children) > 1:
                break
        if len(chain) < MIN_ARM_JOINTS:
            return []
        arms.append((chain, chain[-1].child_body()))
    return arms


def _label(axis, forward, left, up) -> str:
    parts = np.abs([np.dot(axis, forward), np.dot(axis, left), np.dot(axis, up)])
    return ("roll", "pitch", "yaw")[int(np.argmax(parts))]


def _yaml_list(values) -> str:
    return "[" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in values) + "]"


def _wave_sign(plant, context, joint, hand, forward, up) -> float:
    """+1 or -1: the way this joint raises the hand forward (a dance reaches out)."""
    lever = hand.CalcPoseInWorld(context).translation() - _origin(context, joint)
    motion = np.cross(_axis(plant, context, joint), lever)
    return 1.0 if np.dot(motion, forward + up) >= 0 else -1.0


def draft(model: str, package_options: list[str] | None = None,
          name: str | None = None, derived_name: str = "robot" + ".drake_walk.urdf"
          ) -> Draft:
    """The drafted description of `model` (a .urdf/.sdf path or a package:// URL) as
    YAML text with its comments (see the module docstring). InputError, one line, for
    a model that cannot be drafted. A URDF whose floating base is not x forward, y
    left, z up gets a root link that is (Draft.derived_model, to be written beside the
    description as `derived_name`, which the description's model names)."""
    given = parse_package_options(package_options or [])
    from pydrake.multibody.parsing import PackageMap
    probe = PackageMap.MakeEmpty()
    for spec in given:
        probe.Add(spec.name, spec.folder)
    if model.startswith("package://"):
        package = model[len("package://"):].partition("/")[0]
        if not probe.Contains(package):
            found = find_installed_package(package, model[len("package://") + len(package) + 1:])
            if found is None:
                raise InputError(f"{model}: the package '{package}' is in no installed "
                                 f"Python distribution; give --package {package}=FOLDER")
            given.append(found)
    for spec in given:
        if not probe.Contains(spec.name):
            probe.Add(spec.name, str(resolve_package_folder(spec)))
    try:
        path = model_path(model, probe)
        text = read_model_text(path)
    except ValueError as e:
        raise InputError(f"{model}: {e}") from None
    packages, package_notes = model_packages(text, given)
    turned = None  # the model with a root link turned x forward, if it needs one
    with tempfile.TemporaryDirectory(prefix="drake-walk-draft-") as folder:
        tree = _load_tree(str(path), packages)
        plant = tree.plant
        context = plant.CreateDefaultContext()
        plant.SetFreeBodyPose(context, tree.center, RigidTransform())
        legs = _find_legs(tree, context, model)
        forward, left, up, knees = _robot_axes(plant, context, legs)
        R_BC = np.column_stack([forward, left, up])
        frame_angles = [math.degrees(math.acos(np.clip(np.dot(a, b), -1, 1)))
                        for a, b in zip((forward, left, up), np.eye(3))]
        if max(frame_angles) > MAX_FRAME_ANGLE_DEG:
            rpy = [_round(v, 6) for v in RollPitchYaw(RotationMatrix(R_BC.T)).vector()]
            what = (f"the floating base '{tree.center.name()}' is not x forward, y left, "
                    f"z up (x {frame_angles[0]:.0f} deg from forward, the way the knees "
                    f"bend; y {frame_angles[1]:.0f} deg from left; z "
                    f"{frame_angles[2]:.0f} deg from up)")
            if path.suffix.lower() != ".urdf":
                raise InputError(
                    f"{model}: {what}: drake-walk holds the body center upright and "
                    f"walks along its x; give the model a root link so turned (a fixed "
                    f"joint to '{tree.center.name()}' with rpy {_yaml_list(rpy)})")
            turned = Turned(text=turned_root_urdf(text, path.parent, tree.center.name(),
                                                  rpy),
                            center=tree.center.name(), rpy=rpy, why=what)
            path = Path(folder) / f"{path.stem}{TURNED_SUFFIX}"
            path.write_text(turned.text)
            return _finish_draft(model, path, packages, package_notes, turned, name,
                                 derived_name)
        return _finish_draft(model, path, packages, package_notes, None, name,
                             derived_name, tree=tree, context=context, legs=legs,
                             axes=(forward, left, up, knees))


@dataclass
class Turned:
    """A URDF given a root link turned x forward, y left, z up (its text), the model's
    floating base it holds, the rpy of the fixed joint, and why."""
    text: str
    center: str
    rpy: list
    why: str


TURNED_ROOT = "drake_walk_body_center"
TURNED_SUFFIX = ".drake_walk.urdf"
_FILENAME = re.compile(r'filename="([^"]+)"')


def turned_root_urdf(text: str, folder: Path, center: str, rpy) -> str:
    """The URDF text with a new root link joined to `center` by a fixed joint turned
    `rpy`, and relative mesh file names made absolute (the copy lives elsewhere)."""
    def absolute(match):
        name = match.group(1)
        if "://" in name or name.startswith("/"):
            return match.group(0)
        return f'filename="{(folder / name).resolve()}"'

    text = _FILENAME.sub(absolute, text)
    opening = re.search(r"<robot\b[^>]*>", text)
    if opening is None:
        raise InputError("the model has no <robot> element")
    insert = (f'\n  <!-- drake-walk robots new: a root link x forward, y left, z up '
              f'-->\n  <link name="{TURNED_ROOT}"/>\n'
              f'  <joint name="{TURNED_ROOT}_joint" type="fixed">\n'
              f'    <parent link="{TURNED_ROOT}"/>\n    <child link="{center}"/>\n'
              f'    <origin xyz="0 0 0" rpy="{" ".join(f"{v:.9g}" for v in rpy)}"/>\n'
              f'  </joint>')
    return text[:opening.end()] + insert + text[opening.end():]


def _finish_draft(model, path, packages, package_notes, turned, name, derived_name,
                  tree=None, context=None, legs=None, axes=None) -> Draft:
    if tree is None:
        tree = _load_tree(str(path), packages)
        context = tree.plant.CreateDefaultContext()
        tree.plant.SetFreeBodyPose(context, tree.center, RigidTransform())
        legs = _find_legs(tree, context, model)
        axes = _robot_axes(tree.plant, context, legs)
    forward, left, up, knees = axes
    plant = tree.plant
    # Which leg is left: its hip on the robot's left.
    hips_left = [np.dot(_origin(context, chain[0]), left) for _, chain, _ in legs]
    order = [0, 1] if hips_left[0] > hips_left[1] else [1, 0]
    legs = [legs[i] for i in order]
    knees = [knees[i] for i in order]
    arms = _find_arms(tree, context, legs, left, up)

    limb_joints = {j.name() for _, chain, _ in legs for j in chain}
    limb_joints |= {j.name() for chain, _ in arms for j in chain}
    held = {}
    for j in plant.GetJointIndices(tree.instance):
        joint = plant.get_joint(j)
        if joint.num_velocities() == 1 and joint.name() not in limb_joints:
            held[joint.name()] = _clip_into_limits(joint, 0.0)

    mass = plant.CalcTotalMass(context)
    # Arms at their nominal angles before the straight-leg CoM is measured.
    q = plant.GetPositions(context)
    arm_nominal = []
    for chain, _ in arms:
        values = [_round(_clip_into_limits(j, 0.0)) for j in chain]
        arm_nominal.append(values)
        for joint, value in zip(chain, values):
            q[joint.position_start()] = value
    for joint_name, value in held.items():
        q[plant.GetJointByName(joint_name, tree.instance).position_start()] = value
    plant.SetPositions(context, q)
    com = plant.CalcCenterOfMassPositionInWorld(context, [tree.instance])
    soles = [_sole(tree, context, foot, forward, left, up) for foot, _, _ in legs]
    sole_height = np.mean([(plant.EvalBodyPoseInWorld(context, foot) @ s[0]) @ up
                           for (foot, _, _), s in zip(legs, soles)])
    straight_com = float(com @ up - sole_height)
    center_above_com = float(-(com @ up))  # body center at the origin
    com_height = PAPER_COM_HEIGHT_RATIO * straight_com
    hip_y = abs(np.dot(_origin(context, legs[0][1][0]) - _origin(context, legs[1][1][0]),
                       left)) / 2
    sole_length = min(s[2] for s in soles)
    sole_width = min(s[3] for s in soles)
    leg_length = float(np.linalg.norm(_origin(context, legs[0][1][0])
                                      - _origin(context, legs[0][1][-1])))
    half_width = max(hip_y, sole_width / 2 + MIN_FEET_GAP / 2)
    half_step = min(HALF_STEP_PER_SOLE_LENGTH * sole_length,
                    MAX_HALF_STEP_PER_LEG * leg_length)

    # The IK's start: knees bent the way they bend, hips and ankles sharing it so the
    # sole stays flat (pitch angles about `left` sum to zero).
    guess = {}
    for (foot, chain, _), k in zip(legs, knees):
        knee = chain[k]
        lower, upper = knee.position_lower_limits()[0], knee.position_upper_limits()[0]
        knee_angle = (1.0 if upper >= -lower else -1.0) * KNEE_GUESS
        guess[knee.name()] = knee_angle
        pitch = [i for i, j in enumerate(chain) if i != k and
                 abs(np.dot(_axis(plant, context, j), left)) > 0.9]
        hip_pitch = [i for i in pitch if i < k]
        ankle_pitch = [i for i in pitch if i > k]
        knee_turn = np.dot(_axis(plant, context, knee), left) * knee_angle
        if hip_pitch:
            j = chain[hip_pitch[-1]]
            guess[j.name()] = -0.5 * knee_turn / np.dot(_axis(plant, context, j), left)
        if ankle_pitch:
            j = chain[ankle_pitch[0]]
            guess[j.name()] = -0.5 * knee_turn / np.dot(_axis(plant, context, j), left)

    stem = path.name[:-len(TURNED_SUFFIX)] if turned else path.stem
    robot_name = name or re.sub(r"[^A-Za-z0-9_]+", "_", stem).strip("_") or "robot"
    figures = dict(mass_kg=mass, straight_com_height_m=straight_com,
                   com_height_m=com_height, leg_length_m=leg_length,
                   sole_m=(sole_length, sole_width), half_step_width_m=half_width,
                   half_step_length_m=half_step,
                   legs=[[j.name() for j in chain] for _, chain, _ in legs],
                   arms=[[j.name() for j in chain] for chain, _ in arms],
                   held=sorted(held))
    model_text = str(path) if turned else _model_reference(path, packages)

    # A description to find the standing posture with (the IK needs the model loaded
    # as a description); the text is then written from the same numbers.
    com_height, posture_note = _standing_height(
        robot_name, tree.center.name(), model_text, packages, legs, soles, arms,
        arm_nominal, held, guess, center_above_com, straight_com, half_width)
    figures["com_height_m"] = com_height
    period = round(PAPER_STEP_PERIOD * math.sqrt(com_height / PAPER_COM_HEIGHT) / 0.05) * 0.05
    figures["step_period_s"] = period

    lines = _yaml_lines(
        robot_name, model, model_text, packages, package_notes, tree, legs, soles,
        knees, arms, arm_nominal, held, guess, mass, straight_com, center_above_com,
        com_height, posture_note, hip_y, half_width, sole_width, half_step, sole_length,
        leg_length, period, plant, context, forward, left, up)
    if turned:
        at = next(i for i, line in enumerate(lines) if line.text.startswith("model:"))
        lines[at] = Line(f"model: {derived_name}", "beside this file: the model with a "
                                                   "root link turned x forward")
        lines[at:at] = [Line("", f"The model's own frames: {turned.why}. {derived_name} "
                                 f"is it with a root link '{TURNED_ROOT}' joined to "
                                 f"'{turned.center}' by a fixed joint of rpy "
                                 f"{_yaml_list(turned.rpy)}.")]
        center = next(i for i, line in enumerate(lines)
                      if line.text.startswith("body_center:"))
        lines[center] = Line(f"body_center: {TURNED_ROOT}",
                             f"the turned root link, welded to '{turned.center}'")
    return Draft(text=_render(lines), figures=figures,
                 derived_model=turned.text if turned else "")


def _model_reference(path: Path, packages: list[PackageSpec]) -> str:
    """The model as a package:// URL when a package holds it, else its absolute path."""
    for spec in packages:
        try:
            folder = resolve_package_folder(spec)
        except ValueError:
            continue
        if path.resolve().is_relative_to(folder):
            return f"package://{spec.name}/{path.resolve().relative_to(folder).as_posix()}"
    return str(path.resolve())


def _description_for(robot_name, center_name, model_text, packages, legs, soles, arms, arm_nominal,
                     held, guess, center_above_com, com_height, half_width):
    from drake_walk.robots.description import (ArmDescription, FrameDescription,
                                               LegDescription, RobotDescription,
                                               ServoGains, SoleDescription)
    from drake_walk.gait.parameters import GaitParameters
    description = RobotDescription(
        name=robot_name, model=model_text, packages=list(packages),
        body_center=center_name, self_collision=False, held_joints=dict(held),
        initial_guess=dict(guess), nominal_com_height=com_height,
        body_center_height_above_com=center_above_com,
        servos=ServoGains(leg_kp=1e4, leg_kd=100, arm_kp=100, arm_kd=1, held_kp=100,
                          held_kd=1),
        gait=GaitParameters(com_height=com_height, half_step_width=half_width))
    for (foot, chain, _), (position, rpy, length, width, _), side in zip(
            legs, soles, ("left_leg", "right_leg")):
        description.legs.append(LegDescription(
            name=side, joints=[j.name() for j in chain],
            sole=SoleDescription(body=foot.name(), position=list(position),
                                 rpy=list(rpy), length=_floor(length),
                                 width=_floor(width),
                                 contact_sphere_radius=CONTACT_SPHERE_RADIUS)))
    for (chain, hand), nominal, side in zip(arms, arm_nominal, ("left_arm", "right_arm")):
        description.arms.append(ArmDescription(
            name=side, joints=[j.name() for j in chain],
            hand=FrameDescription(body=hand.name()), nominal_positions=list(nominal)))
    return description


def _floor(size: float) -> float:
    """A sole size in whole millimetres, inside the face found."""
    return math.floor(size * 1000 + 1e-6) / 1000


def _standing_height(robot_name, center_name, model_text, packages, legs, soles, arms,
                     arm_nominal, held, guess, center_above_com, straight_com, half_width):
    """The standing CoM height and a note saying how it was chosen: the paper's ratio
    of the straight-leg height if the robot can stand and walk there by
    drake_walk.robots.checks (no torque over its share of an effort limit, no leg
    joint at a limit, the resolver well conditioned), else the first of the straighter
    STRAIGHTER_RATIOS that can; if none, the paper's (the check will say why)."""
    from drake_walk.gait.parameters import GaitParameters
    from drake_walk.robots.checks import check_robot, load_with_geometry
    from drake_walk.robots.posture import nominal_posture
    paper = PAPER_COM_HEIGHT_RATIO * straight_com
    description = _description_for(robot_name, center_name, model_text, packages, legs,
                                   soles, arms, arm_nominal, held, guess,
                                   center_above_com, paper, half_width)
    loaded = load_with_geometry(description)
    first_reached = None
    for ratio in (PAPER_COM_HEIGHT_RATIO, *STRAIGHTER_RATIOS):
        height = _round(ratio * straight_com, 3)
        try:
            nominal_posture(loaded.robot, height, half_width)
        except RuntimeError:
            continue
        first_reached = first_reached or (ratio, height)
        gait = GaitParameters(com_height=height, half_step_width=half_width)
        report = check_robot(description, gait, loaded=loaded)
        if not report.problems:
            if ratio == PAPER_COM_HEIGHT_RATIO:
                return height, ""
            return height, (f"Knees straightened to {ratio:.3f} of the straight-leg "
                            f"height: at the paper's ratio, "
                            f"{report_reason(description, paper, half_width, loaded)}")
    if first_reached is None:
        raise InputError(f"{model_text}: no standing posture with the CoM at "
                         f"{paper:.3f} m ({PAPER_COM_HEIGHT_RATIO:.3f} of the straight-leg "
                         f"height) or straighter, the soles {2 * half_width:.3f} m apart "
                         f"(the IK from knees bent {KNEE_GUESS} rad)")
    return first_reached[1], ("" if first_reached[0] == PAPER_COM_HEIGHT_RATIO else
                              f"Knees straightened to {first_reached[0]:.3f}: the IK "
                              f"found no posture lower")


def report_reason(description, height, half_width, loaded) -> str:
    """The first problem of the check at `height`, for the comment."""
    from drake_walk.gait.parameters import GaitParameters
    from drake_walk.robots.checks import check_robot
    try:
        report = check_robot(description, GaitParameters(com_height=height,
                                                         half_step_width=half_width),
                             loaded=loaded)
    except InputError as e:
        return str(e)
    if not report.problems:
        return "no problem"
    return report.problems[0].line().split(" (")[0].split("; ")[0]


def _render(lines: list[Line]) -> str:
    out = []
    for line in lines:
        if not line.comment:
            out.append(line.text)
        elif not line.text:
            out.append(f"# {line.comment}")
        else:
            out.append(f"{line.text}  # {line.comment}")
    return "\n".join(out) + "\n"


def _yaml_lines(robot_name, model, model_text, packages, package_notes, tree, legs,
                soles, knees, arms, arm_nominal, held, guess, mass, straight_com,
                center_above_com, com_height, posture_note, hip_y, half_width,
                sole_width, half_step, sole_length, leg_length, period, plant, context,
                forward, left, up) -> list[Line]:
    L = Line
    lines = [L("", f"Drafted by `drake-walk robots new {model}`: every number says where "
                   f"it came from."),
             L("", f"{mass:.2f} kg; legs {len(legs[0][1])} + {len(legs[1][1])}, arms "
                   f"{' + '.join(str(len(c)) for c, _ in arms) or 'none'}, "
                   f"{len(held)} joints held. Check it: drake-walk robots check FILE"),
             L(f"name: {robot_name}", "the model file's name"),
             L(f"model: {model_text}", "the model given (a package:// URL where an "
                                        "installed package holds it)")]
    if packages:
        lines.append(L("packages:"))
        for spec, note in zip(packages, package_notes + [""] * len(packages)):
            if spec.folder:
                lines.append(L(f"  - {{name: {spec.name}, folder: {spec.folder}}}",
                               "given with --package"))
            else:
                lines.append(L(f"  - {{name: {spec.name}, distribution: "
                               f"{spec.distribution}, path: {spec.path}}}",
                               "the installed distribution that holds the model's "
                               "package:// files"))
    lines.append(L(f"body_center: {tree.center.name()}", "the model's floating base"))
    lines.append(L("legs:", "left, then right (the hip on the side the knees' forward "
                            "leaves to the left); each the last 6 joints to the foot"))
    for (foot, chain, before), (position, rpy, length, width, count), k, side in zip(
            legs, soles, knees, ("left_leg", "right_leg")):
        lines.append(L(f"  - name: {side}"))
        lines.append(L(f"    joints: {_yaml_list([j.name() for j in chain])}",
                       f"knee: {chain[k].name()} (the pitch joint farthest from hip "
                       f"and ankle)" + (f"; held before it: "
                                        f"{', '.join(j.name() for j in before)}"
                                        if before else "")))
        lines.append(L("    sole:", f"the lowest face of '{foot.name()}''s collision "
                                    f"geometry ({count} points within "
                                    f"{SOLE_FACE_TOLERANCE * 1000:g} mm of the lowest)"))
        lines.append(L(f"      body: {foot.name()}", "the shallowest body of the leg "
                                                     "reaching its lowest point"))
        lines.append(L(f"      position: {_yaml_list([_round(v) for v in position])}",
                       "[m] the face's center, in the foot's frame"))
        lines.append(L(f"      rpy: {_yaml_list([_round(v) for v in rpy])}",
                       "[rad] the frame turned x forward, y left, z up"))
        lines.append(L(f"      length: {_floor(length):g}", f"[m] the face along forward "
                                                              f"({length:.4f}, floored "
                                                              f"to mm)"))
        lines.append(L(f"      width: {_floor(width):g}", f"[m] the face along left "
                                                            f"({width:.4f})"))
        lines.append(L(f"      contact_sphere_radius: {CONTACT_SPHERE_RADIUS:g}",
                       "[m] corner spheres: a convex foot touches in one point"))
    labels = []
    if arms:
        lines.append(L("arms:", "the chains ending farthest left and right, to where "
                                "the hand branches or 7 joints"))
        signs = [None, None]
        left_chain, right_chain = arms[0][0], arms[1][0]
        if len(left_chain) == len(right_chain):
            signs[0] = [1] * len(left_chain)
            signs[1] = []
            for a, b in zip(left_chain, right_chain):
                axis_a, axis_b = _axis(plant, context, a), _axis(plant, context, b)
                mirrored = axis_a - 2 * np.dot(axis_a, left) * left
                signs[1].append(-1 if np.dot(axis_b, mirrored) > 0 else 1)
            counts = {}
            for joint in left_chain:
                label = _label(_axis(plant, context, joint), forward, left, up)
                counts[label] = counts.get(label, 0) + 1
                labels.append(f"{label}_{counts[label]}")
        for (chain, hand), nominal, side, sign in zip(
                arms, arm_nominal, ("left_arm", "right_arm"), signs):
            lines.append(L(f"  - name: {side}"))
            lines.append(L(f"    joints: {_yaml_list([j.name() for j in chain])}"))
            lines.append(L(f"    hand: {{body: {hand.name()}}}", "the last joint's child"))
            lines.append(L(f"    nominal_positions: {_yaml_list(nominal)}",
                           "[rad] zero, or the nearest limit"))
            if sign is not None:
                lines.append(L("    mirror_signs: " + _yaml_list(sign),
                               "the first arm is the reference" if side == "left_arm"
                               else "-1 where the joint's axis mirrors about the "
                                    "sagittal plane (a dance moves both arms alike)"))
    held_text = ", ".join(f"{k}: {_round(v):g}" for k, v in held.items())
    lines.append(L(f"held_joints: {{{held_text}}}", "[rad] every joint of no limb, at "
                                                    "zero or the nearest limit"))
    lines.append(L("self_collision: false", "real models' neighbouring collision meshes "
                                            "overlap"))
    guess_text = ", ".join(f"{k}: {_round(v, 3):g}" for k, v in guess.items())
    lines.append(L(f"initial_guess: {{{guess_text}}}",
                   f"[rad] knees bent {KNEE_GUESS} the way their limits allow, hips and "
                   f"ankles half back: the IK stalls at straight knees"))
    lines.append(L(f"body_center_height_above_com: {_round(center_above_com, 3):g}",
                   "[m] with the legs straight"))
    if posture_note:
        lines.append(L("", posture_note))
    lines.append(L(f"nominal_com_height: {com_height:g}",
                   f"[m] the paper's ratio {PAPER_COM_HEIGHT_RATIO:.3f} of the "
                   f"straight-leg CoM height {straight_com:.3f} m" +
                   (", or straighter (above)" if posture_note else "")))
    lines.append(L("gait:"))
    lines.append(L(f"  half_step_width: {_round(half_width, 3):g}",
                   f"[m] the feet under the hips ({hip_y:.3f} m)" +
                   ("" if half_width == hip_y else
                    f", widened to keep {MIN_FEET_GAP:g} m between the "
                    f"{sole_width:.3f} m soles")))
    lines.append(L(f"  half_step_length: {_round(half_step, 3):g}",
                   f"[m] {HALF_STEP_PER_SOLE_LENGTH:g} of the sole length "
                   f"{sole_length:.3f} m" + (
                       "" if half_step < MAX_HALF_STEP_PER_LEG * leg_length else
                       f", at most {MAX_HALF_STEP_PER_LEG:g} of the leg {leg_length:.3f} m")))
    lines.append(L(f"  step_period: {_round(period, 2):g}",
                   f"[s] the paper's {PAPER_STEP_PERIOD:g} s at {PAPER_COM_HEIGHT} m, "
                   f"scaled by sqrt(c_z / {PAPER_COM_HEIGHT})"))
    lines.append(L(f"  double_support_change_time: "
                   f"{_round(PAPER_DOUBLE_SUPPORT_SHARE * period, 3):g}",
                   f"[s] the paper's share {PAPER_DOUBLE_SUPPORT_SHARE:g} of the period"))
    lines.append(L(f"  com_height: {com_height:g}", "[m] the nominal CoM height"))
    leg_kp = round(LEG_KP_PER_KG * mass, -2)
    arm_kp = round(ARM_KP_PER_KG * mass, -1)
    held_kp = round(HELD_KP_PER_KG * mass, -1)
    lines.append(L("servos:", f"scaled from the mass {mass:.2f} kg"))
    lines.append(L(f"  leg_kp: {leg_kp:g}", f"[N m/rad] {LEG_KP_PER_KG:g} per kg (the "
                                            f"bundled robots: 295 to 554)"))
    lines.append(L(f"  leg_kd: {round(leg_kp * LEG_KD_PER_KP, 1):g}",
                   f"[N m s/rad] leg_kp / {1 / LEG_KD_PER_KP:g}"))
    lines.append(L(f"  arm_kp: {arm_kp:g}", f"[N m/rad] {ARM_KP_PER_KG:g} per kg"))
    lines.append(L(f"  arm_kd: {round(arm_kp * ARM_KD_PER_KP, 1):g}",
                   f"[N m s/rad] arm_kp / {1 / ARM_KD_PER_KP:g}"))
    lines.append(L(f"  held_kp: {held_kp:g}", f"[N m/rad] {HELD_KP_PER_KG:g} per kg (a "
                                              f"waist carries the torso)"))
    lines.append(L(f"  held_kd: {round(held_kp * HELD_KD_PER_KP, 1):g}",
                   f"[N m s/rad] held_kp / {1 / HELD_KD_PER_KP:g}"))
    if labels:
        lines.append(L(f"arm_joint_labels: {_yaml_list(labels)}",
                       "each arm joint by its axis at zero (roll x, pitch y, yaw z) and "
                       "its place"))
        dance = _dance(plant, context, arms, arm_nominal, labels, forward, up)
        if dance:
            lines.append(L("dance:", "the arms' pitch joints reach forward and back "
                                     f"({DANCE_AMPLITUDE:g} rad each way, {DANCE_PERIOD:g} s),"
                                     " from the nominal angles"))
            lines.extend(dance)
    return lines


def _dance(plant, context, arms, arm_nominal, labels, forward, up) -> list[Line]:
    chain, hand = arms[0]
    hand_frame = hand.body_frame()
    out = []
    for label, joint, nominal in zip(labels, chain, arm_nominal[0]):
        if not label.startswith("pitch"):
            continue
        sign = _wave_sign(plant, context, joint, hand_frame, forward, up)
        lower, upper = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
        room = (upper - nominal) if sign > 0 else (nominal - lower)
        amplitude = min(DANCE_AMPLITUDE, 0.45 * room)
        if amplitude < 0.05:
            continue
        out.append(Line(f"  - {{joint: {label}, offset: {_round(sign * amplitude, 3):g}, "
                        f"amplitude: {_round(amplitude, 3):g}, period: {DANCE_PERIOD:g},"
                        f" phase: -1.5707963267948966}}",
                        "the sign that raises the hand forward; within the limits"))
        if len(out) == 2:
            break
    return out
