"""The simulated robot: a MultibodyPlant on the ground, with joint servos.

The paper's "real robot" (Sec. V) has local joint servos; here every joint actuator is
one of Drake's PD-controlled actuators (the given servo gains, effort limits from the
model), fed through the plant's desired-state input port.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder

from drake_walk.robots import (
    Robot,
    RobotDescription,
    add_robot,
    apply_contact_filters,
    finalize,
    make_robot,
)
from drake_walk.robots import ServoGains
from drake_walk.config.perturbations import GroundConfig
from drake_walk.plant.ground import add_ground, stand_on_ground

@dataclass
class SimulatedRobot:
    """Handles on the simulated robot inside a diagram being built."""

    plant: MultibodyPlant
    scene_graph: object
    robot: Robot

    def actuated_v_indices(self) -> np.ndarray:
        """The velocity index of each actuated joint, in actuator order (the order of
        the plant's desired-state input port)."""
        plant = self.plant
        return np.array([
            plant.get_joint_actuator(index).joint().velocity_start()
            for index in plant.GetJointActuatorIndices(self.robot.model_instance)])

    def actuator_names(self) -> list[str]:
        """The joint of each actuator, in actuator order."""
        plant = self.plant
        return [plant.get_joint_actuator(index).joint().name()
                for index in plant.GetJointActuatorIndices(self.robot.model_instance)]

    def effort_limits(self) -> np.ndarray:
        """Each actuator's effort limit [N m] from the model, in actuator order."""
        plant = self.plant
        return np.array([
            plant.get_joint_actuator(index).effort_limit()
            for index in plant.GetJointActuatorIndices(self.robot.model_instance)])

    def net_actuation_output(self):
        """The torque each actuator applies [N m] (servo PD plus feed-forward, clamped
        at the effort limit), in actuator order."""
        return self.plant.get_net_actuation_output_port(self.robot.model_instance)

    def desired_state_input(self):
        return self.plant.get_desired_state_input_port(self.robot.model_instance)


def add_simulated_robot(builder: DiagramBuilder, description: RobotDescription,
                        servos: ServoGains, plant_config: MultibodyPlantConfig,
                        ground: GroundConfig | None = None,
                        footsteps=None) -> SimulatedRobot:
    """Adds the plant (`plant_config`), the ground (`ground`, flat by default; with
    `footsteps`, its unevenness tiles lie under them) and the servoed robot.

    Leg joints get the leg servo gains, arm joints the arm gains, every other actuated
    joint (waist, neck, fingers) the held-joint gains."""
    plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    add_ground(plant, ground, footsteps,
               [(leg.sole.length, leg.sole.width) for leg in description.legs])
    model_instance, model_file = add_robot(plant, description)
    finalize(plant, description)
    robot = make_robot(plant, model_instance, description, model_file)
    apply_contact_filters(plant, scene_graph, robot)  # the soles' corner spheres
    leg_joints = {name for leg in robot.legs for name in leg.joint_names}
    arm_joints = {name for arm in robot.arms for name in arm.joint_names}
    for index in plant.GetJointActuatorIndices(model_instance):
        actuator = plant.get_joint_actuator(JointActuatorIndex(int(index)))
        joint = actuator.joint().name()
        if joint in leg_joints:
            gains = PdControllerGains(p=servos.leg_kp, d=servos.leg_kd)
        elif joint in arm_joints:
            gains = PdControllerGains(p=servos.arm_kp, d=servos.arm_kd)
        else:
            gains = PdControllerGains(p=servos.held_kp, d=servos.held_kd)
        actuator.set_controller_gains(gains)
    return SimulatedRobot(plant=plant, scene_graph=scene_graph, robot=robot)


def make_simulator(diagram, plant, initial_q: np.ndarray,
                   simulator_config: SimulatorConfig,
                   ground: GroundConfig | None = None) -> Simulator:
    """A Simulator of `diagram` under `simulator_config`, the plant at `initial_q` (at
    rest; a posture with its soles on z = 0, turned onto a tilted `ground`,
    `drake_walk.plant.ground.stand_on_ground`); not yet initialized (a caller may set
    up the context or a monitor first)."""
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config, simulator)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetPositions(context, initial_q)
    if ground is not None:
        stand_on_ground(plant, context, ground)
    return simulator
