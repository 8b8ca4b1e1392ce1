"""The walking diagram: the paper's Fig. 4, closed around the simulated robot.

ZMP and CoM planners -> walking controller (Eq. 31) -> kinematic resolver (base limb =
support leg, the swing foot and the arms as embedded motions) -> the robot with its
joint servos in contact with the ground -> ZMP estimator (contact forces) and CoM
estimator (joint encoders, anchored at the support sole) -> back to the controller.
"""

from dataclasses import dataclass

import numpy as np

from drake_walk.builders.arm_motion import (
    add_arm_motion,
    arm_motion_log_ports,
    arm_motion_resolver_options,
)
from drake_walk.builders.steered_walk import add_commanded_planner
from drake_walk.builders.stepping import ROBOT, LoopBuilder
from drake_walk.planning.gait_plan import make_gait_plan
from drake_walk.builders.simulation import add_replay_visualization
from drake_walk.gait import (
    FootstepPlan,
    Side,
    ZmpComPlan,
    natural_frequency,
)
from drake_walk.plant import disturbances
from drake_walk.plant import (
    ServoFeedforward,
    SimulatedRobot,
    add_servo_command_hold,
    add_simulated_robot,
    measure_sole_sink,
)
from drake_walk.robots import Robot, make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems.kinematic_resolver import connect_planned_limb_motions
from drake_walk.systems import (
    ComEstimator,
    ComPlanner,
    FootstepZmpPlanner,
    GroundContactMonitor,
    KinematicResolver,
    SwingFootPlanner,
    WalkingController,
    ZmpEstimator,
    ZmpFilter,
)



@dataclass
class WalkDiagram:
    # The one Diagram (controller and robot subdiagrams, loggers), or with `stepped`
    # the two apart (drake_walk.builders.stepping.SteppedLoop); `simulate` runs either.
    diagram: object
    plant: object
    robot: Robot  # the simulated robot's handles
    sim: SimulatedRobot
    footsteps: FootstepPlan
    plan: ZmpComPlan
    initial_q: np.ndarray
    loggers: dict  # signal name -> VectorLogSink (empty for a SteppedLoop: it logs)
    duration: float
    commanded: object = None  # builders.steered_walk.CommandedPlanner, if steered
    # Run on the root context before the simulation starts (the model error), or None.
    setup: object = None
    ground_tilt_degrees: tuple = (0.0, 0.0)
    contact_monitor: object = None  # its GroundContactMonitor (the fall monitor reads it)


def _log_step_start_zmp_desired(loop, zmp_planner, plant):
    """Logs the desired ZMP one plant step ago: what held when the step that produced the
    measured contact forces began (the plant's sampled contact results at t are those
    of the step from t - h to t). Where the desired ZMP jumps, at support changes, the
    desired ZMP at t already has its new value while the contact forces at t are still
    the old step's; compared at the step's start, a jump costs its real lag, not a
    whole log period of error."""
    # Sampled at each step's start (a zero-order hold in the one diagram); the loggers
    # read it before the next sample.
    loop.log("zmp_desired_step_start", zmp_planner.GetOutputPort("zmp_desired"),
             lag=plant.time_step())


def scenario_sole_sink(scenario: Scenario) -> float:
    """The depth [m] the scenario's robot sinks into flat ground of its friction under
    its whole weight (drake_walk.plant.measure_sole_sink)."""
    return measure_sole_sink(
        scenario.robot_description(), scenario.servo_gains(), scenario.plant,
        scenario.simulator, scenario.gait.com_height, scenario.gait.half_step_width,
        scenario.ground.friction)


def build_walk_diagram(scenario: Scenario, steps: int | None = None,
                       feedforward_only: bool = False, meshcat=None,
                       walk_command_source=None, stepped: bool = False
                       ) -> WalkDiagram:
    """The walking diagram for the scenario's footstep plan (`steps` overrides), or,
    with walk.commands or a walk_command_source(builder) -> port, steered by commands.

    The controller's blocks and the robot's systems are built as two parts
    (drake_walk.builders.stepping): joined into one Diagram, or with `stepped` left
    apart as a SteppedLoop that `simulate` steps once per control tick."""
    gait = scenario.gait
    builder = LoopBuilder()
    commanded = None
    steered = bool(scenario.walk.commands) or walk_command_source is not None
    scenario.check_plan_compensation(steered)
    if steered:
        # One online planner stands in for the three fixed-plan planners.
        commanded = add_commanded_planner(builder, scenario, walk_command_source)
        footsteps, plan = commanded.footsteps, commanded.plan
    else:
        footsteps, plan = make_gait_plan(scenario, steps)
    description = scenario.robot_description()
    sim = add_simulated_robot(builder.robot, description, scenario.servo_gains(),
                              scenario.plant, scenario.ground, footsteps)
    plant = sim.plant
    plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, gait.com_height, gait.half_step_width)

    if commanded is not None:
        zmp_planner = com_planner = foot_planner = commanded.planner
    else:
        zmp_planner = builder.AddNamedSystem("zmp_planner", FootstepZmpPlanner(plan))
        com_planner = builder.AddNamedSystem("com_planner", ComPlanner(plan))
        foot_planner = builder.AddNamedSystem(
            "swing_foot_planner", SwingFootPlanner(
                footsteps, scenario.walk.step_height, *model.swing_sole_size))
    gains = scenario.controller
    controller = builder.AddNamedSystem("walking_controller", WalkingController(
        [0.0, 0.0] if feedforward_only else gains.k_p,
        [0.0, 0.0] if feedforward_only else gains.k_c,
        natural_frequency(gait.com_height), feedforward_only=feedforward_only,
        validate=not gains.allow_unstable_gains))
    first_support = footsteps.steps[0].side.other() if footsteps.steps else Side.RIGHT
    resolver = builder.AddNamedSystem("kinematic_resolver", KinematicResolver(
        model, q0, scenario.control_period, gait.com_height,
        initial_base=int(first_support), gains=scenario.resolver,
        actuated_v_indices=sim.actuated_v_indices(),
        sole_sink=scenario_sole_sink(scenario) if scenario.robot.sole_sink_compensation
        else 0.0, sole_tilt=scenario.robot.sole_tilt_compensation,
        foot_force_gain=gains.foot_force_difference_gain,
        foot_force_time_constant=gains.foot_force_difference_time_constant,
        sole_tilt_reference=scenario.robot.sole_tilt_reference,
        com_height_input=True, anchor_landed_sole=scenario.robot.anchor_landed_sole,
        plant_state_size=plant.num_positions() + plant.num_velocities(),
        **arm_motion_resolver_options(scenario, model)))
    if resolver.HasInputPort("zmp_desired"):
        builder.Connect(zmp_planner.GetOutputPort("zmp_desired"),
                        resolver.GetInputPort("zmp_desired"))
    com_estimator = builder.AddNamedSystem("com_estimator", ComEstimator(
        model, plant.num_positions(), plant.num_velocities(),
        sole_tilt=scenario.robot.estimates_sole_tilt,
        tilt_time_constant=scenario.robot.com_estimate_tilt_filter_time_constant,
        period=scenario.control_period, min_tilt=scenario.robot.com_estimate_min_tilt))
    feet = sim.robot.foot_body_names()
    sensors = scenario.sensors
    on_surface = scenario.robot.zmp_on_contact_surface
    zmp_estimator = builder.AddNamedSystem("zmp_estimator", ZmpEstimator(
        plant, feet, on_contact_surface=on_surface) if sensors.contact_force_noise == 0 else
        disturbances.noisy_zmp_estimator(plant, feet, sensors.contact_force_noise,
                                          scenario.control_period, sensors.seed,
                                          on_surface))
    for port, source in (("base_sole_tilt", com_estimator),
                         ("foot_normal_forces", zmp_estimator)):
        if resolver.HasInputPort(port):
            builder.Connect(source.GetOutputPort(port), resolver.GetInputPort(port))
    # The measured ZMP must be band-limited (see ZmpFilter); the desired ZMP passes
    # through the same filter so the controller compares like with like: its ZMP term
    # acts on the filtered error and perfect tracking leaves no lag-induced error.
    zmp_filters = {
        name: builder.AddNamedSystem(f"{name}_filter", ZmpFilter(
            gains.zmp_filter_time_constant, scenario.control_period,
            footsteps.initial_midpoint()[:2]))
        for name in ("zmp_desired", "zmp_measured")}
    contact_monitor = builder.AddNamedSystem(
        "ground_contact_monitor",
        GroundContactMonitor(plant, sim.robot.model_instance, feet))

    connect = builder.Connect
    for port in ("com_desired", "com_velocity_desired"):
        connect(com_planner.GetOutputPort(port), controller.GetInputPort(port))
        # The planned CoM height (constant on flat ground, rising up stairs).
        connect(com_planner.GetOutputPort(port), resolver.GetInputPort(port))
    connect(zmp_planner.GetOutputPort("zmp_desired"),
            zmp_filters["zmp_desired"].GetInputPort("zmp_measured"))
    connect(zmp_filters["zmp_desired"].GetOutputPort("zmp_filtered"),
            controller.GetInputPort("zmp_desired"))
    connect(com_estimator.GetOutputPort("com_measured"),
            controller.GetInputPort("com_measured"))
    connect(zmp_estimator.GetOutputPort("zmp_measured"),
            zmp_filters["zmp_measured"].GetInputPort("zmp_measured"))
    connect(zmp_filters["zmp_measured"].GetOutputPort("zmp_filtered"),
            controller.GetInputPort("zmp_measured"))
    connect(controller.GetOutputPort("com_velocity_command"),
            resolver.GetInputPort("com_velocity_command"))
    arm_source = add_arm_motion(builder, scenario, model, q0, resolver, foot_planner,
                                com_planner, footsteps, None if commanded else plan,
                                commanded.duration if commanded else plan.duration)
    connect_planned_limb_motions(builder, resolver, foot_planner,
                                 zmp_planner.GetOutputPort("support_phase"),
                                 q0[model.arm_q_indices()], arm_source)
    with builder.on(ROBOT):
        add_servo_command_hold(builder, sim, resolver, q0)
    if scenario.robot.servo_feedforward:
        feedforward = builder.AddNamedSystem(
            "servo_feedforward", ServoFeedforward(
                model, sim.actuated_v_indices(), scenario.control_period))
        connect(resolver.GetOutputPort("q_desired"), feedforward.GetInputPort("q_desired"))
        connect(zmp_planner.GetOutputPort("zmp_desired"),
                feedforward.GetInputPort("zmp_desired"))
        connect(com_planner.GetOutputPort("com_acceleration_desired"),
                feedforward.GetInputPort("com_acceleration_desired"))
        connect(zmp_planner.GetOutputPort("support_phase"),
                feedforward.GetInputPort("support_phase"))
        connect(feedforward.get_output_port(),
                plant.get_actuation_input_port(sim.robot.model_instance))
    # What the estimators read: the plant's state and contacts, or through the
    # scenario's sensor noise and delay.
    with builder.on(ROBOT):  # noise and delay run with the plant, at its step
        measured_state, measured_contacts, sensors_setup = disturbances.add_sensors(
            builder, sensors, plant, sim.robot, scenario.control_period)
    connect(measured_state, com_estimator.GetInputPort("plant_state"))
    if resolver.HasInputPort("plant_state"):
        connect(measured_state, resolver.GetInputPort("plant_state"))
    for port in ("base_sole_pose", "base_limb"):
        connect(resolver.GetOutputPort(port), com_estimator.GetInputPort(port))
    connect(measured_contacts, zmp_estimator.GetInputPort("contact_results"))
    connect(plant.get_contact_results_output_port(),
            contact_monitor.GetInputPort("contact_results"))

    disturbances.check_pushed_body(scenario.walk.push, plant, sim.robot.model_instance)
    with builder.on(ROBOT):  # the push acts at every plant step
        disturbances.add_push(builder, scenario.walk.push, sim, footsteps)

    _log_step_start_zmp_desired(builder, zmp_planner, plant)
    builder.log_all({
        "plant_state": plant.get_state_output_port(),
        "com_desired": com_planner.GetOutputPort("com_desired"),
        "com_estimated": com_estimator.GetOutputPort("com_measured"),
        "zmp_desired": zmp_planner.GetOutputPort("zmp_desired"),
        "zmp_measured": zmp_estimator.GetOutputPort("zmp_measured"),
        "foot_normal_forces": zmp_estimator.GetOutputPort("foot_normal_forces"),
        "support": zmp_planner.GetOutputPort("support_phase"),
        "non_sole_contacts": contact_monitor.GetOutputPort("non_sole_contacts"),
        "resolver_damping": resolver.GetOutputPort("damping"),
        "actuation": sim.net_actuation_output(),
        **(commanded.log_ports() if commanded is not None else {}),
        **arm_motion_log_ports(builder, sim, arm_source),
    })
    add_replay_visualization(builder.robot, meshcat)
    name = "walk_feedforward_only" if feedforward_only else "walk"
    diagram, loggers = builder.build(name, stepped, scenario.log_period,
                                     scenario.control_period, plant.time_step())
    return WalkDiagram(diagram=diagram, plant=plant, robot=sim.robot, sim=sim,
                       footsteps=footsteps, plan=plan, initial_q=q0, loggers=loggers,
                       duration=commanded.duration if commanded else plan.duration,
                       commanded=commanded,
                       setup=disturbances.combine_setups(
                           disturbances.model_error_setup(
                               plant, sim.robot, scenario.model_error), sensors_setup),
                       ground_tilt_degrees=tuple(scenario.ground.tilt_degrees),
                       contact_monitor=contact_monitor)






