"""The multibody ZMP of a gait plan, and the plan compensated for it.

The CoM plan (`drake_walk.gait.com_plan`) is made for a rolling sphere: all mass at the
CoM, no angular momentum. The robot's multibody motion of a plan is what the kinematic
resolver of the walking diagram makes of it fed open loop: the CoM velocity command is
the planned CoM velocity plus closed-loop kinematics on the model's CoM error (the
walking controller with k_p = 0), with the planned swing soles, body heading and arms;
q(t), v(t) of the kinematic model, no contact simulation. With walk.arm_motion the
arms move as the walk will move them (drake_walk.planning.arm_plan), so the plan's
whole-body ZMP includes their momentum. Its whole-body ZMP
(`drake_walk.kinematics.multibody_zmp`) minus the plan's desired ZMP is the multibody
error, which `drake_walk.gait.zmp_compensation` removes from the CoM plan.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_walk.planning.arm_plan import planned_arm_references
from drake_walk.planning.resolved_plan import resolve_plan
from drake_walk.gait import FootstepPlan, Side, ZmpComPlan, natural_frequency
from drake_walk.gait.zmp_compensation import CompensationResult, compensate_multibody_zmp
from drake_walk.kinematics.multibody_zmp import (
    MomentumSamples,
    momentum_of_positions,
    zmp_from_momentum,
)
from drake_walk.robots import Robot, make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems.kinematic_resolver import connect_planned_limb_motions
from drake_walk.systems import (
    ComPlanner,
    FootstepZmpPlanner,
    KinematicResolver,
    SwingFootPlanner,
    WalkingController,
)

# Closed-loop kinematics on the model's CoM [1/s] while the resolver follows a plan
# (without it the integrated CoM drifts; with it the model's CoM stays within ~0.1 mm
# of the plan on the default walk).
COM_GAIN = 20.0


@dataclass
class PlannedMotion:
    """The multibody motion of a plan on the kinematic model, sampled uniformly."""

    t: np.ndarray  # (N,) [s]
    q: np.ndarray  # (N, nq)
    v: np.ndarray  # (N, nv), differences of q (not across phase boundaries) mapped to v
    momentum: MomentumSamples  # CoM and momenta at (q, v)


def phase_boundaries(footsteps: FootstepPlan) -> np.ndarray:
    """The start times of a footstep plan's phases but the first [s]: where the planned
    ZMP, hence the momentum rate, may step (single <-> double support)."""
    return np.array([phase.t_start for phase in footsteps.phases[1:]])


def planned_motion(scenario: Scenario, footsteps: FootstepPlan, plan: ZmpComPlan,
                   model: Robot | None = None, com_gain: float = COM_GAIN,
                   simulator: bool = False, arm_references=None) -> PlannedMotion:
    """The multibody motion of `plan` (a ZmpComPlan or a compensated one): the kinematic
    resolver fed the plan (module docstring), on a kinematic model of the scenario's
    robot.

    Samples are the resolver's configuration once per control period at the logger's
    times: the logger at t_k reads the state before the update at t_k, i.e. the
    configuration integrated to t_k. By default the ticks run in a plain loop
    (`drake_walk.planning.resolved_plan.resolve_plan`, the same q(t) to round-off, a
    fraction of the cost); with `simulator` they run in the diagram of Drake systems
    the walk uses (the reference the loop is tested against; its arms are held).
    `arm_references`: the arms' (positions, velocities) at the ticks
    (drake_walk.planning.arm_plan.planned_arm_references), or None (held).
    """
    gait = scenario.gait
    if model is None:
        _, model = make_robot_plant(scenario.robot_description())
    q0 = nominal_posture(model, gait.com_height, gait.half_step_width)
    if simulator:
        t, q = _simulated_motion(scenario, footsteps, plan, model, q0, com_gain)
        com = None
    else:
        t, q, com = resolve_plan(model, q0, footsteps, plan, scenario.control_period,
                                 step_height=scenario.walk.step_height,
                                 gains=scenario.resolver, com_gain=com_gain,
                                 arm_references=arm_references)
    v, momentum = momentum_of_positions(model.plant, t, q, phase_boundaries(footsteps),
                                        com=com)
    return PlannedMotion(t=t, q=q, v=v, momentum=momentum)


def _simulated_motion(scenario: Scenario, footsteps: FootstepPlan, plan: ZmpComPlan,
                      model: Robot, q0: np.ndarray, com_gain: float):
    """(t, q) of planned_motion from a Simulator of the planners, the controller and
    the KinematicResolver."""
    gait = scenario.gait
    dt = scenario.control_period
    builder = DiagramBuilder()
    zmp_planner = builder.AddSystem(FootstepZmpPlanner(plan))
    com_planner = builder.AddSystem(ComPlanner(plan))
    foot_planner = builder.AddSystem(SwingFootPlanner(
        footsteps, scenario.walk.step_height, *model.swing_sole_size))
    first_support = footsteps.steps[0].side.other() if footsteps.steps else Side.RIGHT
    resolver = builder.AddSystem(KinematicResolver(
        model, q0, dt, gait.com_height, initial_base=int(first_support),
        gains=scenario.resolver, com_height_input=True))
    # u = cdot^d + k (c^d - c_model): Eq. (31) without its ZMP term.
    command = builder.AddSystem(WalkingController(
        [0.0, 0.0], [com_gain, com_gain], natural_frequency(gait.com_height),
        validate=False))
    connect = builder.Connect
    for port in ("com_desired", "com_velocity_desired"):
        connect(com_planner.GetOutputPort(port), command.GetInputPort(port))
        connect(com_planner.GetOutputPort(port), resolver.GetInputPort(port))
    for port in ("zmp_desired", "zmp_measured"):  # no ZMP term (k_p = 0)
        connect(zmp_planner.GetOutputPort("zmp_desired"), command.GetInputPort(port))
    connect(resolver.GetOutputPort("com_commanded"), command.GetInputPort("com_measured"))
    connect(command.get_output_port(), resolver.GetInputPort("com_velocity_command"))
    connect_planned_limb_motions(builder, resolver, foot_planner,
                                 zmp_planner.GetOutputPort("support_phase"),
                                 q0[model.arm_q_indices()])
    logger = LogVectorOutput(resolver.GetOutputPort("q_desired"), builder, dt)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.Initialize()
    simulator.AdvanceTo(plan.duration)
    log = logger.FindLog(simulator.get_context())
    sample_times = log.sample_times()
    keep = np.r_[True, np.diff(sample_times) > 0.5 * dt]  # one sample per time
    return sample_times[keep], log.data().T[keep]


def multibody_zmp_of_plan(scenario: Scenario, footsteps: FootstepPlan, plan: ZmpComPlan,
                          model: Robot | None = None, com_gain: float = COM_GAIN,
                          simulator: bool = False, arm_references=None):
    """(t, multibody ZMP (N, 2) [m], the motion) of a plan: `planned_motion`, then the
    momentum ZMP of its samples (rates not differenced across phase boundaries)."""
    if model is None:
        _, model = make_robot_plant(scenario.robot_description())
    motion = planned_motion(scenario, footsteps, plan, model=model, com_gain=com_gain,
                            simulator=simulator, arm_references=arm_references)
    zmp = zmp_from_momentum(motion.momentum, breaks=phase_boundaries(footsteps))
    return motion.t, zmp, motion


def compensated_plan(scenario: Scenario, footsteps: FootstepPlan, plan: ZmpComPlan,
                     model: Robot | None = None, max_passes: int | None = None,
                     simulator: bool = False) -> CompensationResult:
    """`compensate_multibody_zmp` of `plan` with the multibody ZMP error of each
    candidate (`multibody_zmp_of_plan` minus its desired ZMP): a CompensationResult.
    max_passes defaults to the scenario's planner.compensation_passes; `simulator`
    as in planned_motion."""
    if model is None:
        _, model = make_robot_plant(scenario.robot_description())
    passes = scenario.planner.compensation_passes if max_passes is None else max_passes
    # The arms' motion (walk.arm_motion) is the same for every candidate: played once.
    gait = scenario.gait
    dt = scenario.control_period
    arm_references = planned_arm_references(
        scenario, model, nominal_posture(model, gait.com_height, gait.half_step_width),
        footsteps, np.arange(int(np.floor(plan.duration / dt + 1e-9)) + 1) * dt)

    def error(candidate):
        t, zmp, _ = multibody_zmp_of_plan(scenario, footsteps, candidate, model=model,
                                          simulator=simulator,
                                          arm_references=arm_references)
        return t, zmp - candidate.zmp(t)

    return compensate_multibody_zmp(plan, error, max_passes=passes)
