"""Closed-loop walking, built block by block as in the paper's Fig. 4.

    python scripts/walk.py --steps 4 --out runs/walk_script

ZMP planner and CoM planner -> walking controller (Eq. 31) -> kinematic resolver
(CoM Jacobian with embedded motion, Eq. 14-27) -> the humanoid in a MultibodyPlant
with joint servos -> ZMP estimator (contact forces) and CoM estimator (encoders)
-> back to the controller. Every robot-specific name comes from the scenario's robot
description (`drake_walk.robots`). `drake_walk.build_walk_diagram` builds the same
diagram for `drake-walk walk`; this script spells it out so you can change it.
"""

import argparse
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from drake_walk.analysis import plot_zmp_com_against_time
from drake_walk.planning import make_gait_plan
from drake_walk.gait import natural_frequency
from drake_walk.plant import (
    ServoFeedforward,
    add_servo_command_hold,
    add_simulated_robot,
)
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems import (
    ComEstimator,
    ComPlanner,
    FootstepZmpPlanner,
    KinematicResolver,
    SwingFootPlanner,
    WalkingController,
    ZmpEstimator,
    ZmpFilter,
)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=4)
    parser.add_argument("--out", default="runs/walk_script")
    parser.add_argument("--quick", action="store_true", help="two steps only")
    args = parser.parse_args()
    scenario = Scenario()  # the paper's Sec. VI values
    steps = 2 if args.quick else args.steps
    footsteps, plan = make_gait_plan(scenario, steps)

    builder = DiagramBuilder()
    # The "real robot": the robot, ground contact, PD joint servos (Drake actuators).
    description = scenario.robot_description()
    robot = add_simulated_robot(builder, description, scenario.servo_gains(),
                                scenario.plant, scenario.ground)
    plant = robot.plant
    # The resolver and the CoM estimator work on a kinematic model of their own.
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)

    zmp_planner = builder.AddNamedSystem("zmp_planner", FootstepZmpPlanner(plan))
    com_planner = builder.AddNamedSystem("com_planner", ComPlanner(plan))
    feet = builder.AddNamedSystem(
        "swing_foot_planner", SwingFootPlanner(footsteps, scenario.walk.step_height))
    controller = builder.AddNamedSystem("walking_controller", WalkingControllerFor(scenario))
    resolver = builder.AddNamedSystem("kinematic_resolver", KinematicResolver(
        model, q0, scenario.control_period, scenario.gait.com_height,
        initial_base=int(footsteps.steps[0].side.other()), gains=scenario.resolver,
        actuated_v_indices=robot.actuated_v_indices()))
    feedforward = builder.AddNamedSystem("servo_feedforward", ServoFeedforward(
        model, robot.actuated_v_indices(), scenario.control_period))
    zmp_estimator = builder.AddNamedSystem("zmp_estimator", ZmpEstimator(plant, robot.robot.foot_body_names()))
    com_estimator = builder.AddNamedSystem("com_estimator", ComEstimator(
        model, plant.num_positions(), plant.num_velocities()))
    # The controller compares the measured and desired ZMP through the same filter.
    tau = scenario.controller.zmp_filter_time_constant
    midpoint = footsteps.initial_midpoint()
    zmp_desired_filter = builder.AddNamedSystem(
        "zmp_desired_filter", ZmpFilter(tau, scenario.control_period, midpoint))
    zmp_measured_filter = builder.AddNamedSystem(
        "zmp_measured_filter", ZmpFilter(tau, scenario.control_period, midpoint))
    arms = q0[model.arm_q_indices()]
    arm_positions = builder.AddNamedSystem("arm_positions", ConstantVectorSource(arms))
    arm_velocities = builder.AddNamedSystem(
        "arm_velocities", ConstantVectorSource(np.zeros(len(arms))))

    c = builder.Connect
    # Planners -> controller.
    c(com_planner.GetOutputPort("com_desired"), controller.GetInputPort("com_desired"))
    c(com_planner.GetOutputPort("com_velocity_desired"),
      controller.GetInputPort("com_velocity_desired"))
    c(zmp_planner.GetOutputPort("zmp_desired"), zmp_desired_filter.get_input_port())
    c(zmp_desired_filter.get_output_port(), controller.GetInputPort("zmp_desired"))
    # Controller and planned limb motions -> resolver -> servos.
    c(controller.GetOutputPort("com_velocity_command"),
      resolver.GetInputPort("com_velocity_command"))
    for port in ("left_sole_pose_desired", "left_sole_velocity_desired",
                 "right_sole_pose_desired", "right_sole_velocity_desired",
                 "body_orientation_desired"):
        c(feet.GetOutputPort(port), resolver.GetInputPort(port))
    c(zmp_planner.GetOutputPort("support_phase"), resolver.GetInputPort("support_phase"))
    c(arm_positions.get_output_port(), resolver.GetInputPort("arm_positions_desired"))
    c(arm_velocities.get_output_port(), resolver.GetInputPort("arm_velocities_desired"))
    # Joint commands to the servos, held first-order between control ticks.
    add_servo_command_hold(builder, robot, resolver, q0)
    c(resolver.GetOutputPort("q_desired"), feedforward.GetInputPort("q_desired"))
    c(zmp_planner.GetOutputPort("zmp_desired"), feedforward.GetInputPort("zmp_desired"))
    c(com_planner.GetOutputPort("com_acceleration_desired"),
      feedforward.GetInputPort("com_acceleration_desired"))
    c(zmp_planner.GetOutputPort("support_phase"), feedforward.GetInputPort("support_phase"))
    c(feedforward.get_output_port(),
      plant.get_actuation_input_port(robot.robot.model_instance))
    # Sensors -> controller.
    c(plant.get_contact_results_output_port(), zmp_estimator.get_input_port())
    c(zmp_estimator.GetOutputPort("zmp_measured"), zmp_measured_filter.get_input_port())
    c(zmp_measured_filter.get_output_port(), controller.GetInputPort("zmp_measured"))
    c(plant.get_state_output_port(), com_estimator.GetInputPort("plant_state"))
    c(resolver.GetOutputPort("base_sole_pose"), com_estimator.GetInputPort("base_sole_pose"))
    c(resolver.GetOutputPort("base_limb"), com_estimator.GetInputPort("base_limb"))
    c(com_estimator.GetOutputPort("com_measured"), controller.GetInputPort("com_measured"))

    logs = {name: LogVectorOutput(port, builder, scenario.log_period) for name, port in (
        ("com_desired", com_planner.GetOutputPort("com_desired")),
        ("com_measured", com_estimator.GetOutputPort("com_measured")),
        ("zmp_desired", zmp_planner.GetOutputPort("zmp_desired")),
        ("zmp_measured", zmp_estimator.GetOutputPort("zmp_measured")))}
    diagram = builder.Build()
    diagram.set_name("walk_script")

    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q0)
    simulator.AdvanceTo(plan.duration)

    data = {name: log.FindLog(context) for name, log in logs.items()}
    t = data["com_desired"].sample_times()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plot_zmp_com_against_time(
        out / "walk_script.png", t, data["com_desired"].data().T,
        data["zmp_desired"].data().T, com_measured=data["com_measured"].data().T,
        zmp_measured=data["zmp_measured"].data().T, title=f"{steps} steps (Fig. 4 diagram)")
    com_error = data["com_desired"].data()[:2] - data["com_measured"].data()[:2]
    print(f"walked {steps} steps in {plan.duration:.1f} s; CoM RMS error (x, y) "
          f"{np.sqrt(np.mean(com_error**2, axis=1)).round(4)} m; wrote {out}")


def WalkingControllerFor(scenario):
    """The paper's controller with the scenario's gains (Eq. 31)."""
    return WalkingController(scenario.controller.k_p, scenario.controller.k_c,
                             natural_frequency(scenario.gait.com_height))


if __name__ == "__main__":
    main()
