"""The drake-walk humanoid: loading it, naming its limbs, and its nominal posture.

The robot (models/humanoid/humanoid.urdf) matches the paper's KIST adult-size humanoid in
the numbers the controller depends on: total mass 67.68 kg and a CoM height of 0.687 m in
the nominal walking posture (Sec. VI). It has a floating body center (`pelvis`, with the
torso and head welded to it), two 6-DOF legs and two 6-DOF arms, a joint actuator with
an effort limit on each of its 24 joints, four sole contact spheres per foot, and coarse
collision shapes on the other links so that a fall shows as a non-sole contact.

Frames: world z up; each sole frame sits at the center of its sole rectangle, on the
sole plane, x forward, z up. The ankle axes are 0.034 m behind the sole center.
"""

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Frame, JacobianWrtVariable, ModelInstanceIndex
from pydrake.solvers import Solve

from drake_walk.paths import MODELS_PACKAGE_NAME, models_dir, repository_relative

LIMB_NAMES = ("left_leg", "right_leg", "left_arm", "right_arm")
MODEL_URL = f"package://{MODELS_PACKAGE_NAME}/humanoid/humanoid.urdf"
BODY_CENTER_NAME = "pelvis"
SOLE_BODY_NAMES = ("left_foot", "right_foot")  # the bodies of the sole frames

_LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
_ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_yaw",
               "wrist_pitch")
_END_FRAMES = {"left_leg": "left_sole", "right_leg": "right_sole",
               "left_arm": "left_hand", "right_arm": "right_hand"}

# The nominal arm posture [rad], left arm, in _ARM_JOINTS order: arms hanging, slightly
# out from the torso, elbows bent 0.5 rad (elbow flexion is negative about +y). The right
# arm mirrors it (roll and yaw change sign). Away from the straight-elbow singularity,
# so the 6x6 hand Jacobian is full rank here.
NOMINAL_LEFT_ARM = (0.1, 0.12, 0.0, -0.5, 0.0, 0.0)

# Tolerance [m] on the nominal CoM and sole positions, checked after each solve.
_NOMINAL_TOLERANCE = 1e-6
_CACHE_SIZE = 16


@dataclass(frozen=True)
class Limb:
    """One 6-DOF limb, from the body center outward."""
    name: str                       # e.g. "left_leg"
    joint_names: tuple[str, ...]    # from the body center outward
    end_frame_name: str             # "left_sole", "right_sole", "left_hand", "right_hand"
    q_indices: np.ndarray           # int array: positions of its joints in the plant's q
    v_indices: np.ndarray           # int array: their velocities in the plant's v


@dataclass(frozen=True)
class Humanoid:
    """Handles on the humanoid inside a finalized plant."""
    plant: MultibodyPlant
    model_instance: ModelInstanceIndex
    limbs: dict[str, Limb]
    model_file: str                 # repo-relative path, "models/humanoid/humanoid.urdf"

    def body_center_frame(self) -> Frame:
        """The pelvis body frame (the floating base, the paper's body center)."""
        return self.plant.GetBodyByName(BODY_CENTER_NAME, self.model_instance).body_frame()

    def end_frame(self, limb_name: str) -> Frame:
        """The end frame of a limb: a sole frame for a leg, a hand frame for an arm."""
        return self.plant.GetFrameByName(self.limbs[limb_name].end_frame_name,
                                         self.model_instance)

    def floating_q_indices(self) -> np.ndarray:
        """The pelvis's 7 positions in q: quaternion (w, x, y, z), then position [m]."""
        start = self._pelvis().floating_positions_start()
        return np.arange(start, start + 7)

    def floating_v_indices(self) -> np.ndarray:
        """The pelvis's 6 velocities in v: angular [rad/s], then translational [m/s]."""
        start = self._pelvis().floating_velocities_start_in_v()
        return np.arange(start, start + 6)

    def _pelvis(self):
        return self.plant.GetBodyByName(BODY_CENTER_NAME, self.model_instance)


def limb_joint_names(limb_name: str) -> tuple[str, ...]:
    """The six joint names of a limb, from the body center outward."""
    side, kind = limb_name.split("_")
    return tuple(f"{side}_{j}" for j in (_LEG_JOINTS if kind == "leg" else _ARM_JOINTS))


def model_path() -> str:
    """The humanoid URDF's absolute path on this machine."""
    return str(models_dir() / "humanoid" / "humanoid.urdf")


def add_humanoid(plant: MultibodyPlant, parser: Parser | None = None) -> ModelInstanceIndex:
    """Adds the humanoid to `plant` (before Finalize) and returns its model instance.

    Registers models/ as the package `drake_walk_models` in the parser's package map and
    loads MODEL_URL. With a SceneGraph registered to the plant the collision and visual
    geometry come along; without one, only the multibody part.
    """
    parser = parser if parser is not None else Parser(plant)
    if not parser.package_map().Contains(MODELS_PACKAGE_NAME):
        parser.package_map().AddPackageXml(str(models_dir() / "package.xml"))
    (model_instance,) = parser.AddModelsFromUrl(MODEL_URL)
    return model_instance


def make_humanoid(plant: MultibodyPlant, model_instance: ModelInstanceIndex) -> Humanoid:
    """The Humanoid handles for a finalized plant that holds the humanoid."""
    if not plant.is_finalized():
        raise RuntimeError("make_humanoid needs a finalized plant (call plant.Finalize())")
    limbs = {}
    for name in LIMB_NAMES:
        joints = [plant.GetJointByName(j, model_instance) for j in limb_joint_names(name)]
        limbs[name] = Limb(
            name=name,
            joint_names=tuple(j.name() for j in joints),
            end_frame_name=_END_FRAMES[name],
            q_indices=np.array([j.position_start() for j in joints], dtype=int),
            v_indices=np.array([j.velocity_start() for j in joints], dtype=int))
    return Humanoid(plant=plant, model_instance=model_instance, limbs=limbs,
                    model_file=repository_relative(model_path()))


def make_humanoid_plant(time_step: float = 0.0) -> tuple[MultibodyPlant, Humanoid]:
    """A finalized plant holding only the humanoid, without SceneGraph (kinematics use)."""
    plant = MultibodyPlant(time_step)
    model_instance = add_humanoid(plant)
    plant.Finalize()
    return plant, make_humanoid(plant, model_instance)


def nominal_arm_posture(limb_name: str) -> np.ndarray:
    """The nominal joint angles [rad] of an arm ("left_arm" or "right_arm")."""
    q = np.array(NOMINAL_LEFT_ARM)
    if limb_name == "right_arm":
        q[[1, 2, 4]] *= -1.0    # roll and yaws mirror about the sagittal plane
    elif limb_name != "left_arm":
        raise ValueError(f"{limb_name!r} is not an arm; expected 'left_arm' or 'right_arm'")
    return q


_nominal_cache: "OrderedDict[tuple, tuple[MultibodyPlant, np.ndarray]]" = OrderedDict()


def nominal_posture(humanoid: Humanoid, com_height: float = 0.687,
                    half_step_width: float = 0.09) -> np.ndarray:
    """The full plant q of the nominal walking posture.

    Soles flat on z = 0 at (0, +half_step_width) (left) and (0, -half_step_width)
    (right), yaw 0; pelvis upright; arms at nominal_arm_posture(); the humanoid's CoM
    exactly at (0, 0, com_height) [m]. Solved by inverse kinematics, memoized per plant.
    Other joints in the plant keep their default positions.

    Raises:
        RuntimeError if the posture is out of reach (e.g. com_height too high).
    """
    plant, instance = humanoid.plant, humanoid.model_instance
    key = (id(plant), int(instance), float(com_height), float(half_step_width))
    cached = _nominal_cache.get(key)
    if cached is not None and cached[0] is plant:
        return cached[1].copy()
    q = _solve_nominal_posture(humanoid, com_height, half_step_width)
    # The cache holds the plant itself so that its id cannot be reused while cached.
    _nominal_cache[key] = (plant, q)
    if len(_nominal_cache) > _CACHE_SIZE:
        _nominal_cache.popitem(last=False)
    return q.copy()


def _solve_nominal_posture(humanoid: Humanoid, com_height: float,
                           half_step_width: float) -> np.ndarray:
    plant, instance = humanoid.plant, humanoid.model_instance
    world = plant.world_frame()
    ik = InverseKinematics(plant, with_joint_limits=True)
    q_var, prog = ik.q(), ik.get_mutable_prog()
    # Soles flat at (0, y, 0) with yaw 0: the sole center, the tip of its x axis (y and z
    # fixed) and of its y axis (z fixed). Point constraints stay well conditioned where an
    # orientation constraint with zero bound does not (~1e-5 rad from SNOPT).
    inf = np.inf
    for limb_name, y in (("left_leg", half_step_width), ("right_leg", -half_step_width)):
        sole = humanoid.end_frame(limb_name)
        for p_SQ, lower, upper in (((0, 0, 0), (0, y, 0), (0, y, 0)),
                                   ((1, 0, 0), (-inf, y, 0), (inf, y, 0)),
                                   ((0, 1, 0), (-inf, -inf, 0), (inf, inf, 0))):
            ik.AddPositionConstraint(sole, np.array(p_SQ, float), world,
                                     np.array(lower, float), np.array(upper, float))
    # Pelvis upright: its quaternion fixed at identity.
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    prog.AddBoundingBoxConstraint(identity, identity,
                                  q_var[humanoid.floating_q_indices()[:4]])
    # Drake's ComPositionConstraint takes no model-instance subset: a CoM constraint of
    # our own, valued and differentiated in double (the CoM Jacobian wrt qdot is dc/dq).
    p_com = np.array([0.0, 0.0, com_height])
    prog.AddConstraint(_ComOfInstance(plant, instance), p_com, p_com, q_var)

    # Initial guess: pelvis above the feet, knees bent, arms at their nominal posture.
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, plant.GetBodyByName(BODY_CENTER_NAME, instance),
                          RigidTransform([0.0, 0.0, com_height + 0.06]))
    q0 = plant.GetPositions(context)
    for side in ("left", "right"):
        leg = humanoid.limbs[f"{side}_leg"].q_indices
        q0[leg[2:5]] = (-0.45, 0.9, -0.45)
        arm = humanoid.limbs[f"{side}_arm"].q_indices
        q_arm = nominal_arm_posture(f"{side}_arm")
        q0[arm] = q_arm
        prog.AddBoundingBoxConstraint(q_arm, q_arm, q_var[arm])
    prog.AddQuadraticErrorCost(1e-3 * np.eye(len(q0)), q0, q_var)
    result = Solve(prog, q0)
    q = result.GetSolution(q_var)

    plant.SetPositions(context, q)
    com_error = np.abs(plant.CalcCenterOfMassPositionInWorld(context, [instance]) - p_com)
    sole_error = max(
        np.abs(humanoid.end_frame(name).CalcPoseInWorld(context).translation()
               - [0.0, sign * half_step_width, 0.0]).max()
        for name, sign in (("left_leg", 1.0), ("right_leg", -1.0)))
    if not result.is_success() or max(com_error.max(), sole_error) > _NOMINAL_TOLERANCE:
        raise RuntimeError(
            f"nominal_posture: no posture with the CoM at height {com_height} m and the "
            f"soles at y = +-{half_step_width} m (solver {result.get_solver_id().name()}: "
            f"{result.get_solution_result()}, CoM error {com_error.max():.3g} m)")
    return q


class _ComOfInstance:
    """q -> the CoM [m] of one model instance in world, as a MathematicalProgram function.

    Accepts float or AutoDiffXd q (the solver's gradients come by the chain rule).
    """

    def __init__(self, plant: MultibodyPlant, model_instance: ModelInstanceIndex):
        self._plant = plant
        self._instances = [model_instance]
        self._context = plant.CreateDefaultContext()

    def __call__(self, q):
        is_autodiff = q.dtype == object
        self._plant.SetPositions(self._context, ExtractValue(q).ravel() if is_autodiff else q)
        com = self._plant.CalcCenterOfMassPositionInWorld(self._context, self._instances)
        if not is_autodiff:
            return com
        world = self._plant.world_frame()
        J = self._plant.CalcJacobianCenterOfMassTranslationalVelocity(
            self._context, self._instances, JacobianWrtVariable.kQDot, world, world)
        return InitializeAutoDiff(com, J @ ExtractGradient(q))
