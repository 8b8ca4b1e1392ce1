"""The resolver's open-loop motion of a gait plan, in a plain loop (no Simulator).

`drake_walk.planning.multibody_plan.planned_motion` builds the walking diagram's planners,
a WalkingController with k_p = 0 and a KinematicResolver, and runs a Simulator: at
every control tick t_k the resolver's discrete update reads the planners and the
controller through the diagram (Python LeafSystems, port by port) and integrates its
configuration. The multibody compensation does that once per evaluation, and the
diagram's machinery around each tick's kinematics (port evaluations, caches, the
planners' and the controller's Python callbacks) was over half of its cost.

`resolve_plan` computes the same tick sequence directly: per tick one kinematics
snapshot (`PlantedLegResolver`), the same feedback terms, the same `resolve`, the same
forward Euler step and re-anchoring of the base sole, with the same formulas; the
planners' values come from their array methods for all ticks at once (the per-tick
scalar path's to round-off), so q(t) is the Simulator's to ~1e-14 rad (tests hold the
two together at 1e-9 rad). It mirrors `KinematicResolver._update` for the case
planned_motion runs (no sole sink, no hand task, arms held), sharing its per-tick
pieces (`kinematics.task_feedback`); if that update changes, the test against the
Simulator path fails.

It also returns each sample's CoM (the snapshot's, at the same q), which the momentum
ZMP needs, so it need not be computed again.
"""

import numpy as np

from drake_walk.gait import FootstepPlan, Side, ZmpComPlan
from drake_walk.gait.footsteps import SupportPhase
from drake_walk.gait.swing import (
    SwingFootTrajectory,
    angular_velocity_of_rpy_rates,
    rotations_rpy,
)
from drake_walk.kinematics.com_jacobian import contiguous_index
from drake_walk.kinematics.planted_leg import PlantedLegResolver
from drake_walk.kinematics.resolver_gains import ResolverGains
from drake_walk.kinematics.rotations import rotation_error_fast
from drake_walk.kinematics.task_feedback import anchor_floating_base, feedback_twist
from drake_walk.robots import Robot


def resolve_plan(model: Robot, q0: np.ndarray, footsteps: FootstepPlan,
                 plan: ZmpComPlan, control_period: float, *, step_height: float,
                 gains: ResolverGains, com_gain: float, arm_references=None,
                 damped: list | None = None):
    """(t (N,), q (N, nq), com (N, 3)) of the resolver fed `plan` open loop from q0.

    Sample k is the configuration before the update at t_k = k * control_period (what
    planned_motion's logger reads), for t_k up to plan.duration; com is its CoM.
    The CoM velocity command is cdot^d + com_gain (c^d - c) (Eq. 31 with k_p = 0),
    c the model's CoM, its height held on the plan's c_z^d; the soles and the body
    heading follow `footsteps` (swing arcs of `step_height`), the arms are held at q0 or, with `arm_references` (positions,
    velocities), each (N, arm joints) at the ticks' times, follow them as the
    resolver's arm ports would feed them. `damped`, a list, gets (t_k, limb name,
    lambda) for each tick whose resolution was damped (a Jacobian near singular: a leg
    near straight, beyond what the plan asks of it without damping).
    """
    plant = model.plant
    context = plant.CreateDefaultContext()
    kin = PlantedLegResolver(model)
    sole_frames = model.sole_frames()
    body_frame, body_center = model.body_center_frame(), model.body_center()
    leg_names = tuple(leg.name for leg in model.legs)
    limb_v = np.concatenate([limb.v_indices for limb in model.limbs.values()])
    limb_q, limb_v = contiguous_index(limb_v + 1), contiguous_index(limb_v)
    arm_q = contiguous_index(model.arm_q_indices())
    sole_length, sole_width = model.swing_sole_size
    feet = [SwingFootTrajectory(footsteps, side, step_height, sole_length=sole_length,
                                sole_width=sole_width)
            for side in (Side.LEFT, Side.RIGHT)]
    base_of_support = {SupportPhase.LEFT: 0, SupportPhase.RIGHT: 1}

    dt = float(control_period)
    count = int(np.floor(plan.duration / dt + 1e-9)) + 1
    t_all = np.arange(count) * dt
    q_all = np.empty((count, plant.num_positions()))
    com_all = np.empty((count, 3))

    # Every input of every tick at once (the planners' array methods: the scalar
    # per-tick ones to round-off), as Python floats or rows for the loop.
    # On terrain the CoM height follows the plan (the walk's com_height_input) and the
    # soles tilt with their footprints; on flat ground these are the constant height
    # and rotations about z, to the bit.
    com_plan, com_rate_plan = plan.com(t_all), plan.com_velocity(t_all)
    com_desired = com_plan[:, :2].tolist()
    com_velocity_desired = com_rate_plan[:, :2].tolist()
    com_height_desired = com_plan[:, 2].tolist()
    com_height_rate = com_rate_plan[:, 2].tolist()
    support_phase = plan.support_phase(t_all).tolist()
    soles = [foot.evaluate(t_all) for foot in feet]
    sole_position = [sole.position for sole in soles]
    sole_velocity = [sole.velocity for sole in soles]
    sole_rate = [np.column_stack(angular_velocity_of_rpy_rates(
        sole.pitch, sole.yaw, sole.roll_rate, sole.pitch_rate, sole.yaw_rate))
        for sole in soles]
    sole_rotation = [rotations_rpy(sole.roll, sole.pitch, sole.yaw) for sole in soles]
    body_rotation = _z_rotations(0.5 * (soles[0].yaw + soles[1].yaw))

    q = np.asarray(q0, dtype=float).copy()
    arm_hold = q[arm_q].copy()  # arm positions desired; their velocities are zero
    k_c = float(com_gain)
    k_height, k_body = gains.com_height, gains.body_orientation
    k_foot, k_foot_rotation, k_arm = (gains.foot_position, gains.foot_orientation,
                                      gains.arm_joints)
    first_support = footsteps.steps[0].side.other() if footsteps.steps else Side.RIGHT
    base = int(first_support)
    plant.SetPositions(context, q)
    anchor = sole_frames[base].CalcPoseInWorld(context)
    swing_velocity = np.zeros(6)
    last = count - 1
    for k in range(count):
        # The context holds q (set above, or by the re-anchoring of the last tick).
        kin.update(context)
        q_all[k] = q
        com = kin.com
        com_all[k] = com
        if k == last:
            break
        wanted_base = base_of_support.get(support_phase[k], base)
        if wanted_base != base:  # the new base sole is anchored where the model has it
            base = wanted_base
            anchor = kin.sole_pose[base]
        # u = cdot^d + k_c (c^d - c): the WalkingController's Eq. 31 with k_p = 0.
        (cx, cy), (vx, vy) = com_desired[k], com_velocity_desired[k]
        x, y, z = com.tolist()
        com_velocity = np.array([vx + k_c * (cx - x), vy + k_c * (cy - y),
                                 com_height_rate[k] + k_height
                                 * (com_height_desired[k] - z)])
        body_angular_velocity = k_body * rotation_error_fast(body_rotation[k],
                                                             kin.body_rotation)
        # The other sole's embedded motion with its pose error fed back: [v; omega].
        other = 1 - base
        feedback_twist(swing_velocity, sole_velocity[other][k], sole_rate[other][k],
                       sole_position[other][k], sole_rotation[other][k],
                       kin.sole_position(other), kin.sole_rotation(other), k_foot,
                       k_foot_rotation)
        if arm_references is None:
            arm_qdot = k_arm * (arm_hold - q[arm_q])
        else:
            arm_qdot = arm_references[1][k] + k_arm * (arm_references[0][k] - q[arm_q])
        v = kin.resolve(leg_names[base], com_velocity, body_angular_velocity,
                        swing_velocity, arm_qdot)
        if damped is not None:
            limb, damping = max(kin.damping.items(), key=lambda item: item[1])
            if damping > 0.0:
                damped.append((float(t_all[k]), limb, float(damping)))
        q[limb_q] += dt * v[limb_v]  # the limb joints, forward Euler
        q = anchor_floating_base(plant, context, q, sole_frames[base], body_frame,
                                 body_center, anchor)
    return t_all, q_all, com_all


def _z_rotations(yaw: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations about world z by each yaw (RollPitchYaw(0, 0, yaw))."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((len(yaw), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R
