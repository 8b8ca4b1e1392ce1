"""The simulated robot alone, standing: its servos hold the nominal posture.

The plant with nothing around it but a constant servo command: what `drake-walk bench`
times the walking diagram against, and what `measure_sole_sink` lets settle.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_walk.plant.simulated_robot import SimulatedRobot, add_simulated_robot
from drake_walk.robots import RobotDescription, make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario


@dataclass
class StandingPlant:
    diagram: object
    sim: SimulatedRobot
    initial_q: np.ndarray  # the nominal posture, also the servos' command


def build_standing_plant(scenario: Scenario,
                         description: RobotDescription | None = None) -> StandingPlant:
    """The scenario's plant, ground and servoed robot (`description`, default the
    scenario's), the servos' desired state fixed at the nominal posture."""
    if description is None:
        description = scenario.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, scenario, description)
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    actuated = sim.actuated_v_indices()
    # Revolute joints: a joint's position index is its velocity index + 1 (quaternion).
    desired = np.concatenate([q0[actuated + 1], np.zeros(len(actuated))])
    source = builder.AddNamedSystem("nominal_posture", ConstantVectorSource(desired))
    builder.Connect(source.get_output_port(), sim.desired_state_input())
    diagram = builder.Build()
    diagram.set_name("plant_only")
    return StandingPlant(diagram=diagram, sim=sim, initial_q=q0)
