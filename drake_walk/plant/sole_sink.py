"""How far the soles sink into the ground under the robot's weight.

Point contact is compliant: a sole carrying the whole robot sits a fraction of a
millimetre below the ground (0.78 mm for the bundled humanoid with the default plant).
The kinematic model the resolver drives is rigid and plants its base sole on z = 0, so
the real robot is that much lower than the model says: the swing foot, commanded to
approach the ground at rest, touches down tens of milliseconds early, and in double
support the soles' commanded heights, not the plan, decide how the weight is shared.
The resolver commands each sole lower by the sink of its planned share of the weight
(`KinematicResolver(sole_sink=...)`); this module measures the sink on the simulated
plant, once per robot and plant configuration.
"""

import copy

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_walk.perturbations import GroundConfig
from drake_walk.plant.simulated_robot import add_simulated_robot
from drake_walk.robots import description_yaml, make_robot_plant, nominal_posture
from drake_walk.scenario import Scenario

# Long enough for the standing robot's contact transient to die out (it settles within
# about 0.2 s on the bundled robots).
SETTLE_TIME = 0.5  # [s]


def measure_sole_sink(scenario: Scenario, settle_time: float = SETTLE_TIME) -> float:
    """The depth [m] a sole sinks into flat ground carrying the robot's whole weight.

    The scenario's robot and plant (time step, contact model, servos) stand on flat
    ground with the scenario's friction, servos holding the nominal posture, for
    `settle_time`; point contact is linear in depth, so the two soles' depths under
    their shares of the weight add up to the depth of one sole under all of it."""
    description = scenario.robot_description()
    key = (description_yaml(description), repr(scenario.plant), repr(scenario.robot),
           scenario.gait.com_height, scenario.gait.half_step_width,
           scenario.ground.friction, float(settle_time))
    if key not in _MEASURED:
        _MEASURED[key] = _measured(scenario, settle_time)
    return _MEASURED[key]


_MEASURED = {}  # measure_sole_sink's key -> depth [m]: one settling run per process


def _measured(scenario: Scenario, settle_time: float) -> float:
    flat = copy.copy(scenario)
    flat.ground = GroundConfig(friction=scenario.ground.friction)
    description = flat.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, flat, description)
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, flat.gait.com_height, flat.gait.half_step_width)
    actuated = sim.actuated_v_indices()
    # Revolute joints: a joint's position index is its velocity index + 1 (quaternion).
    desired = np.concatenate([q0[actuated + 1], np.zeros(len(actuated))])
    source = builder.AddSystem(ConstantVectorSource(desired))
    builder.Connect(source.get_output_port(), sim.desired_state_input())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    plant_context = sim.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    sim.plant.SetPositions(plant_context, q0)
    simulator.AdvanceTo(settle_time)
    heights = [frame.CalcPoseInWorld(plant_context).translation()[2]
               for frame in sim.robot.sole_frames()]
    return float(max(0.0, -sum(heights)))
