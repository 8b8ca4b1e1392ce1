"""The multibody ZMP of a planned walk: what the whole robot's motion does to the ZMP.

The CoM plan (`com_plan`) is made for a rolling sphere: all mass at the CoM, no angular
momentum. The robot's multibody motion of a plan is what the kinematic resolver makes of
it fed open loop (CoM velocity command = the planned CoM velocity plus a closed-loop
kinematics term on the model's CoM error, the planned swing soles, body heading and
arms): q(t), v(t) of the kinematic model, no contact simulation.

From q, v the momenta about the world origin O, P = m cdot and L_O (Drake's
CalcSpatialMomentumInWorldAboutPoint), differentiated along the motion, give the ZMP on
flat ground (z = 0). Newton-Euler about O with the contact wrench reduced to a force f
at the ZMP p = (p_x, p_y, 0) and a vertical moment:

    dL_O/dt = c x (m g_vec) + p x f,        f = dP/dt + m g e_z,

whose x and y rows give

    p_x = (m g c_x - dL_O,y/dt) / f_z,       p_y = (m g c_y + dL_O,x/dt) / f_z.

For the rolling sphere (L about the CoM zero, c_z constant) this is p = c - c_z cddot/g,
the planner's own relation, so the difference between this ZMP and the plan's is the
multibody error: the centroidal angular momentum rate and any CoM height motion.

Plain functions over a kinematic plant; `planned_motion` runs the resolver (a discrete
Drake system) in a diagram without a MultibodyPlant simulation.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from drake_walk.gait import GRAVITY  # the rolling-sphere model's g


@dataclass
class PlannedMotion:
    """The multibody motion of a plan on the kinematic model, sampled uniformly."""

    t: np.ndarray  # (N,) [s]
    q: np.ndarray  # (N, nq)
    v: np.ndarray  # (N, nv), central differences of q mapped to v


@dataclass
class MomentumSamples:
    """Whole-body CoM and momenta about the world origin along a motion (world frame)."""

    t: np.ndarray  # (N,) [s]
    com: np.ndarray  # (N, 3) [m]
    linear: np.ndarray  # (N, 3) [kg m/s], P
    angular: np.ndarray  # (N, 3) [kg m^2/s], L_O
    mass: float  # [kg]


def momentum_samples(plant, t, q, v, context=None) -> MomentumSamples:
    """CoM, P and L_O of `plant` at each row of q, v (Drake's spatial momentum about O)."""
    context = plant.CreateDefaultContext() if context is None else context
    n = len(t)
    com, linear, angular = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    origin = np.zeros(3)
    for i in range(n):
        plant.SetPositions(context, q[i])
        plant.SetVelocities(context, v[i])
        h = plant.CalcSpatialMomentumInWorldAboutPoint(context, origin)
        angular[i], linear[i] = h.rotational(), h.translational()
        com[i] = plant.CalcCenterOfMassPositionInWorld(context)
    mass = plant.CalcTotalMass(context)
    return MomentumSamples(np.asarray(t, dtype=float), com, linear, angular, float(mass))


def piecewise_gradient(values: np.ndarray, t: np.ndarray, breaks=()) -> np.ndarray:
    """d values / dt along axis 0 by np.gradient within each piece between `breaks`
    (times where the derivative may jump: a sample at a break starts the next piece),
    so that a step is not smeared over the samples beside it."""
    t = np.asarray(t, dtype=float)
    cuts = np.searchsorted(t, np.asarray(sorted(breaks), dtype=float) - 1e-9)
    edges = np.unique(np.r_[0, cuts[(cuts > 0) & (cuts < len(t))], len(t)])
    out = np.empty_like(np.asarray(values, dtype=float))
    for start, stop in zip(edges[:-1], edges[1:]):
        if stop - start >= 3:
            out[start:stop] = np.gradient(values[start:stop], t[start:stop], axis=0,
                                          edge_order=2)
        elif stop - start == 2:
            out[start:stop] = np.gradient(values[start:stop], t[start:stop], axis=0)
        else:  # a lone sample: the one-sided difference to its neighbour
            j = start + 1 if start + 1 < len(t) else start - 1
            out[start:stop] = (values[j] - values[start]) / (t[j] - t[start])
    return out


def zmp_from_momentum(samples: MomentumSamples, breaks=(),
                      gravity: float = GRAVITY) -> np.ndarray:
    """The flat-ground ZMP (N, 2) [m] of sampled momenta (module docstring); the
    momentum rates are finite differences along t that do not cross `breaks` (the
    plan's phase boundaries, where the planned ZMP, hence the momentum rate, steps)."""
    t = samples.t
    P_dot = piecewise_gradient(samples.linear, t, breaks)
    L_dot = piecewise_gradient(samples.angular, t, breaks)
    mg = samples.mass * gravity
    f_z = P_dot[:, 2] + mg
    p_x = (mg * samples.com[:, 0] - L_dot[:, 1]) / f_z
    p_y = (mg * samples.com[:, 1] + L_dot[:, 0]) / f_z
    return np.column_stack([p_x, p_y])


def multibody_zmp_of_states(plant, t, q, v, breaks=(), gravity: float = GRAVITY
                            ) -> np.ndarray:
    """The flat-ground ZMP (N, 2) of a sampled motion q(t), v(t) of `plant`."""
    return zmp_from_momentum(momentum_samples(plant, t, q, v), breaks, gravity)


def velocities_from_positions(plant, t, q, breaks=(), context=None) -> np.ndarray:
    """v (N, nv) from sampled q by central differences of q that do not cross `breaks`
    (second-order one-sided at the ends of each piece: the velocity is continuous at a
    break but its rate steps), mapped to v with MultibodyPlant.MapQDotToVelocity."""
    context = plant.CreateDefaultContext() if context is None else context
    qdot = piecewise_gradient(np.asarray(q, dtype=float), t, breaks)
    v = np.empty((len(t), plant.num_velocities()))
    for i in range(len(t)):
        plant.SetPositions(context, q[i])
        v[i] = plant.MapQDotToVelocity(context, qdot[i])
    return v


class _ComCommand(LeafSystem):
    """u = cdot_plan (x, y) + k (c_plan - c_model) (x, y): the plan fed to the resolver
    with closed-loop kinematics on the model's CoM (its integration would drift)."""

    def __init__(self, gain: float):
        super().__init__()
        self._gain = float(gain)
        self._c_d = self.DeclareVectorInputPort("com_desired", 3)
        self._v_d = self.DeclareVectorInputPort("com_velocity_desired", 3)
        self._c = self.DeclareVectorInputPort("com_model", 3)
        self.DeclareVectorOutputPort("com_velocity_command", 2, self._calc)

    def _calc(self, context, output):
        error = self._c_d.Eval(context) - self._c.Eval(context)
        output.SetFromVector(self._v_d.Eval(context)[:2] + self._gain * error[:2])


def planned_motion(scenario, footsteps, plan, com_gain: float = 20.0,
                   model=None) -> PlannedMotion:
    """The multibody motion of `plan` (a ZmpComPlan or a compensated one): the kinematic
    resolver of the walking diagram fed the plan (module docstring), on its own model.

    Samples are the resolver's configuration once per control period, at the logger's
    times (the logger at t_k reads the state before the update at t_k, i.e. the
    configuration integrated to t_k; the model's CoM then matches the plan's at t_k to
    about 0.1 mm on the default walk).
    """
    from drake_walk.planners import ComPlanner, FootstepZmpPlanner, SwingFootPlanner
    from drake_walk.resolver import ARM_NAMES, KinematicResolver
    from drake_walk.robot import make_humanoid_plant, nominal_posture

    gait = scenario.gait
    if model is None:
        _, model = make_humanoid_plant()
    q0 = nominal_posture(model, gait.com_height, gait.half_step_width)
    dt = scenario.control_period
    builder = DiagramBuilder()
    zmp_planner = builder.AddSystem(FootstepZmpPlanner(plan))
    com_planner = builder.AddSystem(ComPlanner(plan))
    foot_planner = builder.AddSystem(SwingFootPlanner(footsteps, scenario.walk.step_height))
    first_support = footsteps.steps[0].side.other() if footsteps.steps else 1
    resolver = builder.AddSystem(KinematicResolver(
        model, q0, dt, gait.com_height, initial_base=int(first_support),
        gains=scenario.resolver))
    command = builder.AddSystem(_ComCommand(com_gain))
    arm_q = np.concatenate([model.limbs[name].q_indices for name in ARM_NAMES])
    arm_positions = builder.AddSystem(ConstantVectorSource(q0[arm_q]))
    arm_velocities = builder.AddSystem(ConstantVectorSource(np.zeros(len(arm_q))))
    connect = builder.Connect
    connect(com_planner.GetOutputPort("com_desired"), command.GetInputPort("com_desired"))
    connect(com_planner.GetOutputPort("com_velocity_desired"),
            command.GetInputPort("com_velocity_desired"))
    connect(resolver.GetOutputPort("com_commanded"), command.GetInputPort("com_model"))
    connect(command.get_output_port(), resolver.GetInputPort("com_velocity_command"))
    for port in ("left_sole_pose_desired", "left_sole_velocity_desired",
                 "right_sole_pose_desired", "right_sole_velocity_desired",
                 "body_orientation_desired"):
        connect(foot_planner.GetOutputPort(port), resolver.GetInputPort(port))
    connect(zmp_planner.GetOutputPort("support_phase"), resolver.GetInputPort("support_phase"))
    connect(arm_positions.get_output_port(), resolver.GetInputPort("arm_positions_desired"))
    connect(arm_velocities.get_output_port(),
            resolver.GetInputPort("arm_velocities_desired"))
    logger = LogVectorOutput(resolver.GetOutputPort("q_desired"), builder, dt)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.Initialize()
    simulator.AdvanceTo(plan.duration)
    log = logger.FindLog(simulator.get_context())
    sample_times = log.sample_times()
    q = log.data().T.copy()
    keep = np.r_[True, np.diff(sample_times) > 0.5 * dt]  # one sample per time
    t, q = sample_times[keep], q[keep]
    v = velocities_from_positions(model.plant, t, q, phase_boundaries(footsteps))
    return PlannedMotion(t=t, q=q, v=v)


def multibody_zmp_of_plan(scenario, footsteps, plan, model=None, com_gain: float = 20.0):
    """(t, multibody ZMP (N, 2), the motion) of a plan: `planned_motion` then
    `multibody_zmp_of_states` on the kinematic model."""
    from drake_walk.robot import make_humanoid_plant

    if model is None:
        _, model = make_humanoid_plant()
    motion = planned_motion(scenario, footsteps, plan, com_gain=com_gain, model=model)
    zmp = multibody_zmp_of_states(model.plant, motion.t, motion.q, motion.v,
                                  breaks=phase_boundaries(footsteps))
    return motion.t, zmp, motion


def phase_boundaries(footsteps) -> np.ndarray:
    """The start times of a footstep plan's phases but the first [s]: where the planned
    ZMP may step (single <-> double support)."""
    return np.array([phase.t_start for phase in footsteps.phases[1:]])


def error_statistics(error: np.ndarray) -> dict:
    """Max |e| and RMS per axis (x, y) [m] of an (N, 2) ZMP error."""
    error = np.asarray(error, dtype=float)
    return dict(max=np.abs(error).max(axis=0).tolist(),
                rms=np.sqrt(np.mean(error ** 2, axis=0)).tolist())


def compensated_plan(scenario, footsteps, plan, model=None, max_passes: int = 4,
                     tolerance: float = 2e-4):
    """`zmp_compensation.compensate_multibody_zmp` of `plan` with this module's
    multibody ZMP error (the resolver fed each candidate plan): a CompensationResult."""
    from drake_walk.robot import make_humanoid_plant
    from drake_walk.zmp_compensation import compensate_multibody_zmp

    if model is None:
        _, model = make_humanoid_plant()

    def error(candidate):
        t, zmp, _ = multibody_zmp_of_plan(scenario, footsteps, candidate, model=model)
        return t, zmp - candidate.zmp(t)

    return compensate_multibody_zmp(plan, error, max_passes=max_passes,
                                    tolerance=tolerance)
