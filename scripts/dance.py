"""The dual-arm dance of the paper's first experiment (Sec. VI, Figs. 5-6), block by block.

    python scripts/dance.py [--duration S] [--out DIR] [--quick]

The arms dance; the kinematic resolver (the CoM Jacobian with embedded motion, Eq. 14-27)
moves the legs so that the CoM stays where it is. This is the tutorial version of
drake_walk.dancing.build_dance_diagram: the same wiring, spelled out.
"""

import argparse
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantValueSource,
    ConstantVectorSource,
    LogVectorOutput,
)

from drake_walk.analysis import plot_zmp_com_against_time
from drake_walk.plant import add_simulated_robot
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario
from drake_walk.systems import (
    ArmDanceSource,
    ComEstimator,
    ComRegulator,
    KinematicResolver,
    ZmpEstimator,
)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, help="dance length [s] (default 12)")
    parser.add_argument("--out", default="dance", help="output folder")
    parser.add_argument("--quick", action="store_true", help="a 2 s dance (for tests)")
    args = parser.parse_args()

    scenario = Scenario()  # the paper's robot and gains
    duration = 2.0 if args.quick else args.duration
    if duration is not None:  # the same dance, squeezed into `duration`
        scenario.dance.duration = duration
        scenario.dance.ramp_time = min(scenario.dance.ramp_time, duration / 2)
    scenario.validate()
    c_z = scenario.gait.com_height

    builder = DiagramBuilder()
    # The "real robot" (Sec. V): a MultibodyPlant on the ground with joint servos.
    description = scenario.robot_description()
    sim = add_simulated_robot(builder, description, scenario.servo_gains(),
                              scenario.plant, scenario.ground)
    plant = sim.plant
    # The controller's own kinematic model of the robot (same q layout, no dynamics).
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, c_z, scenario.gait.half_step_width)
    arm_q = model.arm_q_indices()

    # Arm joint references (Fig. 5): embedded joint-space motions for the resolver.
    dance = builder.AddNamedSystem("arm_dance",
                                   ArmDanceSource(scenario.dance,
                                                  scenario.dance.waves_for(description.dance),
                                                  model.arm_layout(), q0[arm_q]))
    resolver = builder.AddNamedSystem("kinematic_resolver", KinematicResolver(
        model, q0, scenario.control_period, c_z, initial_base=1, gains=scenario.resolver,
        actuated_v_indices=sim.actuated_v_indices()))
    for port in ("arm_positions_desired", "arm_velocities_desired"):
        builder.Connect(dance.GetOutputPort(port), resolver.GetInputPort(port))

    # Both feet stay where they stand: the right leg is the base limb, the left sole an
    # embedded end-point motion at rest. Body upright; double support throughout.
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q0)
    for side in ("left", "right"):
        pose = model.end_frame(f"{side}_leg").CalcPoseInWorld(context)
        source = builder.AddNamedSystem(f"{side}_sole_pose_desired",
                                        ConstantValueSource(AbstractValue.Make(pose)))
        builder.Connect(source.get_output_port(),
                        resolver.GetInputPort(f"{side}_sole_pose_desired"))
    for name, value in (("left_sole_velocity_desired", np.zeros(6)),
                        ("right_sole_velocity_desired", np.zeros(6)),
                        ("body_orientation_desired", np.zeros(3)),
                        ("support_phase", np.zeros(1))):
        source = builder.AddNamedSystem(name, ConstantVectorSource(value))
        builder.Connect(source.get_output_port(), resolver.GetInputPort(name))

    # Feedback: the CoM from joint encoders, anchored at the base sole, and a regulator
    # that turns its error into the CoM velocity command u = k (c^d - c).
    com_estimator = builder.AddNamedSystem("com_estimator", ComEstimator(
        model, plant.num_positions(), plant.num_velocities()))
    builder.Connect(plant.get_state_output_port(),
                    com_estimator.GetInputPort("plant_state"))
    builder.Connect(resolver.GetOutputPort("base_sole_pose"),
                    com_estimator.GetInputPort("base_sole_pose"))
    builder.Connect(resolver.GetOutputPort("base_limb"),
                    com_estimator.GetInputPort("base_limb"))
    regulator = builder.AddNamedSystem("com_regulator",
                                       ComRegulator(scenario.dance.com_gain))
    target = builder.AddNamedSystem(
        "com_desired", ConstantVectorSource(np.array([0.0, 0.0, c_z])))
    builder.Connect(target.get_output_port(), regulator.GetInputPort("com_desired"))
    builder.Connect(com_estimator.GetOutputPort("com_measured"),
                    regulator.GetInputPort("com_measured"))
    builder.Connect(regulator.GetOutputPort("com_velocity_command"),
                    resolver.GetInputPort("com_velocity_command"))
    # The resolver's joint positions and velocities are the servos' set points.
    builder.Connect(resolver.GetOutputPort("servo_state_desired"),
                    sim.desired_state_input())

    # What we judge the result by: the ZMP from the soles' contact forces, and the state.
    zmp_estimator = builder.AddNamedSystem("zmp_estimator", ZmpEstimator(plant, sim.robot.foot_body_names()))
    builder.Connect(plant.get_contact_results_output_port(),
                    zmp_estimator.GetInputPort("contact_results"))
    state_log = LogVectorOutput(plant.get_state_output_port(), builder,
                                scenario.log_period)
    state_log.set_name("plant_state_logger")
    zmp_log = LogVectorOutput(zmp_estimator.GetOutputPort("zmp_measured"), builder,
                              scenario.log_period)
    zmp_log.set_name("zmp_measured_logger")
    diagram = builder.Build()
    diagram.set_name("dance")

    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    root = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(root), q0)
    # The robot settles on its servos, then dances from dance.start_time.
    end_time = scenario.dance.start_time + scenario.dance.duration
    simulator.AdvanceTo(end_time)

    # The true CoM of each logged configuration, and the measured ZMP.
    states = state_log.FindLog(root)
    t = states.sample_times()
    scratch = plant.CreateDefaultContext()
    com = []
    for x in states.data().T:
        plant.SetPositions(scratch, x[:plant.num_positions()])
        com.append(plant.CalcCenterOfMassPositionInWorld(scratch))
    com = np.array(com)
    zmp = zmp_log.FindLog(root).data().T[:len(t)]
    dancing = t >= scenario.dance.start_time
    com_deviation = np.linalg.norm(com[dancing, :2] - com[dancing][0, :2], axis=1).max()
    zmp_deviation = np.abs(zmp[dancing] - zmp[dancing][0]).max()
    print(f"dance: {scenario.dance.duration:g} s; the CoM moved {1e3 * com_deviation:.2f}"
          f" mm, the ZMP {1e3 * zmp_deviation:.1f} mm (the paper: about +-10 mm)")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plot_zmp_com_against_time(
        out / "com_zmp.png", t, np.tile([0.0, 0.0, c_z], (len(t), 1)),
        np.tile(zmp[dancing][0], (len(t), 1)), com_measured=com, zmp_measured=zmp,
        title="CoM and ZMP while dancing (dashed: CoM target and initial ZMP)")
    print(f"wrote {out / 'com_zmp.png'}")


if __name__ == "__main__":
    main()
