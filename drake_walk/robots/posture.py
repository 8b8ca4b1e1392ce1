"""The nominal standing posture of a robot, by inverse kinematics.

Soles flat on the ground at (0, +-half_step_width), the body center upright, the arms
at their nominal angles, the joints of no limb held, and the robot's CoM exactly at
(0, 0, com_height): the posture the walk and the dance start from.
"""

from collections import OrderedDict

import numpy as np
from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, ModelInstanceIndex
from pydrake.solvers import Solve

from drake_walk.robots.robot import Robot

# Tolerance [m] on the nominal CoM and sole positions, checked after each solve.
_NOMINAL_TOLERANCE = 1e-6
_CACHE_SIZE = 16

_nominal_cache: "OrderedDict[tuple, tuple[MultibodyPlant, np.ndarray]]" = OrderedDict()


def nominal_posture(robot: Robot, com_height: float, half_step_width: float
                    ) -> np.ndarray:
    """The full plant q of the nominal standing posture.

    Soles flat on z = 0 at (0, +half_step_width) (left leg) and (0, -half_step_width)
    (right leg), yaw 0; the body center upright; the arms at their nominal angles and
    the joints of no limb at their held positions; the robot's CoM exactly at
    (0, 0, com_height) [m]. Solved by inverse kinematics, memoized per plant.

    Raises:
        RuntimeError if the posture is out of reach (e.g. com_height too high).
    """
    plant, instance = robot.plant, robot.model_instance
    key = (id(plant), int(instance), float(com_height), float(half_step_width))
    cached = _nominal_cache.get(key)
    if cached is not None and cached[0] is plant:
        return cached[1].copy()
    q = _solve_nominal_posture(robot, com_height, half_step_width)
    # The cache holds the plant itself so that its id cannot be reused while cached.
    _nominal_cache[key] = (plant, q)
    if len(_nominal_cache) > _CACHE_SIZE:
        _nominal_cache.popitem(last=False)
    return q.copy()


def nominal_arm_positions(robot: Robot) -> np.ndarray:
    """The arms' nominal joint angles [rad], arm after arm (robot.arm_q_indices order)."""
    arms = robot.description.arms
    return np.array([q for arm in arms for q in arm.nominal_positions], dtype=float)


def _solve_nominal_posture(robot: Robot, com_height: float,
                           half_step_width: float) -> np.ndarray:
    plant, instance = robot.plant, robot.model_instance
    world = plant.world_frame()
    ik = InverseKinematics(plant, with_joint_limits=True)
    q_var, prog = ik.q(), ik.get_mutable_prog()
    # Soles flat at (0, y, 0) with yaw 0: the sole center, the tip of its x axis (y and z
    # fixed) and of its y axis (z fixed). Point constraints stay well conditioned where an
    # orientation constraint with zero bound does not (~1e-5 rad from SNOPT).
    inf = np.inf
    sole_targets = tuple(zip(robot.sole_frames(), (half_step_width, -half_step_width)))
    for sole, y in sole_targets:
        for p_SQ, lower, upper in (((0, 0, 0), (0, y, 0), (0, y, 0)),
                                   ((1, 0, 0), (-inf, y, 0), (inf, y, 0)),
                                   ((0, 1, 0), (-inf, -inf, 0), (inf, inf, 0))):
            ik.AddPositionConstraint(sole, np.array(p_SQ, float), world,
                                     np.array(lower, float), np.array(upper, float))
    # The body center upright: its quaternion fixed at identity.
    identity = np.array([1.0, 0.0, 0.0, 0.0])
    prog.AddBoundingBoxConstraint(identity, identity,
                                  q_var[robot.floating_q_indices()[:4]])
    # Drake's ComPositionConstraint takes no model-instance subset: a CoM constraint of
    # our own, valued and differentiated in double (the CoM Jacobian wrt qdot is dc/dq).
    p_com = np.array([0.0, 0.0, com_height])
    prog.AddConstraint(_ComOfInstance(plant, instance), p_com, p_com, q_var)

    # Initial guess: the body center above the feet, the description's guess of the
    # leg joints, the arms and held joints where they are held.
    description = robot.description
    context = plant.CreateDefaultContext()
    plant.SetFreeBodyPose(context, robot.body_center(), RigidTransform(
        [0.0, 0.0, com_height + description.body_center_height_above_com]))
    q0 = plant.GetPositions(context)
    for joint, value in description.initial_guess.items():
        q0[plant.GetJointByName(joint, instance).position_start()] = value
    for arm, arm_description in zip(robot.arms, description.arms):
        q_arm = np.array(arm_description.nominal_positions, dtype=float)
        q0[arm.q_indices] = q_arm
        prog.AddBoundingBoxConstraint(q_arm, q_arm, q_var[arm.q_indices])
    held = robot.held_q_indices()
    if len(held):
        q_held = np.array(list(description.held_joints.values()), dtype=float)
        q0[held] = q_held
        prog.AddBoundingBoxConstraint(q_held, q_held, q_var[held])
    prog.AddQuadraticErrorCost(1e-3 * np.eye(len(q0)), q0, q_var)
    def errors(q):
        plant.SetPositions(context, q)
        com_error = np.abs(plant.CalcCenterOfMassPositionInWorld(context, [instance])
                           - p_com)
        sole_error = max(
            np.abs(sole.CalcPoseInWorld(context).translation() - [0.0, y, 0.0]).max()
            for sole, y in sole_targets)
        return com_error, sole_error

    result = Solve(prog, q0)
    q = result.GetSolution(q_var)
    com_error, sole_error = errors(q)
    if result.is_success() and max(com_error.max(), sole_error) > _NOMINAL_TOLERANCE:
        # SNOPT stops at its own feasibility tolerance (Talos: 1.1e-6 m); started at
        # its answer, a second solve lands well inside ours.
        result = Solve(prog, q)
        q = result.GetSolution(q_var)
        com_error, sole_error = errors(q)
    if not result.is_success() or max(com_error.max(), sole_error) > _NOMINAL_TOLERANCE:
        raise RuntimeError(
            f"nominal_posture: no posture of robot '{description.name}' with the CoM "
            f"at height {com_height} m and the soles at y = +-{half_step_width} m "
            f"(solver {result.get_solver_id().name()}: {result.get_solution_result()}, "
            f"CoM error {com_error.max():.3g} m)")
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
