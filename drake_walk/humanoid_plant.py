"""The simulated robot: the humanoid in a MultibodyPlant on the ground, with joint servos.

The paper's "real robot" (Sec. V) has local joint servos; here every joint actuator is
one of Drake's PD-controlled actuators (gains from the scenario, effort limits from the
model), fed through the plant's desired-state input port.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, LinearSystem, Multiplexer

from drake_walk.robot import Humanoid, add_humanoid, make_humanoid
from drake_walk.scenario import Scenario

GROUND_FRICTION = 1.0


@dataclass
class SimulatedHumanoid:
    """Handles on the simulated robot inside a diagram being built."""

    plant: MultibodyPlant
    scene_graph: object
    humanoid: Humanoid

    def actuated_v_indices(self) -> np.ndarray:
        """The velocity index of each actuated joint, in actuator order (the order of
        the plant's desired-state input port)."""
        plant = self.plant
        return np.array([
            plant.get_joint_actuator(index).joint().velocity_start()
            for index in plant.GetJointActuatorIndices(self.humanoid.model_instance)])

    def desired_state_input(self):
        return self.plant.get_desired_state_input_port(self.humanoid.model_instance)


def add_servo_command_hold(builder: DiagramBuilder, sim: SimulatedHumanoid, resolver,
                           initial_q: np.ndarray) -> None:
    """Feeds the resolver's joint commands to the servos with a first-order hold.

    Between control ticks the position command moves on at the resolved joint velocity:
    q_command = q_initial + integral of the resolver's joint velocities, summed at the
    plant's step by a discrete LinearSystem (C++: nothing in Python runs every plant
    step). A command held constant would step every tick and kick the soles with a
    torque impulse each time. It equals the resolver's own integration up to one plant
    step of lag.
    """
    plant = sim.plant
    actuated_v = sim.actuated_v_indices()
    n, h = len(actuated_v), plant.time_step()
    integrator = builder.AddNamedSystem("servo_velocity_integrator", LinearSystem(
        A=np.eye(n), B=h * np.eye(n), C=np.eye(n), D=np.zeros((n, n)), time_period=h))
    start = builder.AddNamedSystem("servo_initial_positions", ConstantVectorSource(
        np.asarray(initial_q, dtype=float)[actuated_v + 1]))
    positions = builder.AddNamedSystem("servo_position_command", Adder(2, n))
    state = builder.AddNamedSystem("servo_state_command", Multiplexer([n, n]))
    velocity = resolver.GetOutputPort("servo_velocity_desired")
    builder.Connect(velocity, integrator.get_input_port())
    builder.Connect(start.get_output_port(), positions.get_input_port(0))
    builder.Connect(integrator.get_output_port(), positions.get_input_port(1))
    builder.Connect(positions.get_output_port(), state.get_input_port(0))
    builder.Connect(velocity, state.get_input_port(1))
    builder.Connect(state.get_output_port(), sim.desired_state_input())


def add_ground(plant: MultibodyPlant) -> None:
    """A flat, rigid ground with its top at z = 0 and friction, and a slab to see.

    A large box rather than a HalfSpace: the same contact for the soles' spheres,
    without Drake's warning that half spaces take no part in deformable contact."""
    friction = CoulombFriction(GROUND_FRICTION, GROUND_FRICTION)
    world = plant.world_body()
    depth = 1.0
    plant.RegisterCollisionGeometry(world, RigidTransform([0.0, 0.0, -depth / 2]),
                                    Box(200.0, 200.0, depth), "ground", friction)
    plant.RegisterVisualGeometry(world, RigidTransform([0.0, 0.0, -0.01]),
                                 Box(8.0, 4.0, 0.02), "ground_visual",
                                 np.array([0.75, 0.75, 0.72, 1.0]))


def add_simulated_humanoid(builder: DiagramBuilder, scenario: Scenario
                           ) -> SimulatedHumanoid:
    """Adds the plant (scenario.plant config), the ground and the servoed humanoid."""
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    add_ground(plant)
    model_instance = add_humanoid(plant)
    plant.Finalize()
    servos = scenario.robot.servos
    for index in plant.GetJointActuatorIndices(model_instance):
        actuator = plant.get_joint_actuator(JointActuatorIndex(int(index)))
        is_leg = "leg" in _limb_kind(actuator.joint().name())
        gains = (PdControllerGains(p=servos.leg_kp, d=servos.leg_kd) if is_leg
                 else PdControllerGains(p=servos.arm_kp, d=servos.arm_kd))
        actuator.set_controller_gains(gains)
    return SimulatedHumanoid(plant=plant, scene_graph=scene_graph,
                             humanoid=make_humanoid(plant, model_instance))


def _limb_kind(joint_name: str) -> str:
    leg_words = ("hip", "knee", "ankle")
    return "leg" if any(word in joint_name for word in leg_words) else "arm"
