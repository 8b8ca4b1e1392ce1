"""Drake as the referee of the paper's kinematics: the velocities Drake's own Jacobians
give for a resolved whole-body velocity (used by the tests of every robot)."""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable


def full_velocity(robot, body_velocity, qdot):
    """Drake's generalized velocity from the paper's [rdot_o; omega_o] and limb rates
    (joints of no limb at 0)."""
    v = np.zeros(robot.plant.num_velocities())
    v[robot.floating_v_indices()] = np.concatenate([body_velocity[3:],
                                                    body_velocity[:3]])
    for name, rates in qdot.items():
        v[robot.limbs[name].v_indices] = rates
    return v


def drake_com_velocity(plant, context, v):
    world = plant.world_frame()
    return plant.CalcJacobianCenterOfMassTranslationalVelocity(
        context, JacobianWrtVariable.kV, world, world) @ v


def drake_end_velocity(plant, context, frame, v):
    """[v; omega] of a frame's origin in world (the paper's order)."""
    world = plant.world_frame()
    J = plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, frame, np.zeros(3), world, world)
    spatial = J @ v
    return np.concatenate([spatial[3:], spatial[:3]])
