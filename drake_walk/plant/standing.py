"""The simulated robot alone, standing: its servos hold the nominal posture.

The plant with nothing around it but a constant servo command: what `drake-walk bench`
times the walking diagram against, and what `measure_sole_sink` lets settle.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_walk.plant.simulated_robot import SimulatedRobot, add_simulated_robot
from drake_walk.config.perturbations import GroundConfig
from drake_walk.robots import RobotDescription, make_robot_plant, nominal_posture
from drake_walk.robots import ServoGains


@dataclass
class StandingPlant:
    diagram: object
    sim: SimulatedRobot
    initial_q: np.ndarray  # the nominal posture, also the servos' command


def build_standing_plant(description: RobotDescription, servos: ServoGains,
                         plant_config: MultibodyPlantConfig, com_height: float,
                         half_step_width: float,
                         ground: GroundConfig | None = None) -> StandingPlant:
    """The plant, ground and servoed robot, the servos' desired state fixed at the
    nominal posture for `com_height` [m] with the feet `half_step_width` [m] either
    side of the centre."""
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, description, servos, plant_config, ground)
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, com_height, half_step_width)
    actuated = sim.actuated_v_indices()
    # Revolute joints: a joint's position index is its velocity index + 1 (quaternion).
    desired = np.concatenate([q0[actuated + 1], np.zeros(len(actuated))])
    source = builder.AddNamedSystem("nominal_posture", ConstantVectorSource(desired))
    builder.Connect(source.get_output_port(), sim.desired_state_input())
    diagram = builder.Build()
    diagram.set_name("plant_only")
    return StandingPlant(diagram=diagram, sim=sim, initial_q=q0)
