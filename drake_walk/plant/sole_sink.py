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

from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig

from drake_walk.config.perturbations import GroundConfig
from drake_walk.plant.simulated_robot import make_simulator
from drake_walk.plant.standing import build_standing_plant
from drake_walk.robots import RobotDescription, description_yaml
from drake_walk.robots import ServoGains

# Long enough for the standing robot's contact transient to die out (it settles within
# about 0.2 s on the bundled robots).
SETTLE_TIME = 0.5  # [s]


def measure_sole_sink(description: RobotDescription, servos: ServoGains,
                      plant_config: MultibodyPlantConfig,
                      simulator_config: SimulatorConfig, com_height: float,
                      half_step_width: float, friction: float,
                      settle_time: float = SETTLE_TIME) -> float:
    """The depth [m] a sole sinks into flat ground carrying the robot's whole weight.

    The robot on its plant (time step, contact model) and servos stands on flat ground
    of the given friction, servos holding the nominal posture for `com_height` [m]
    and `half_step_width` [m], for `settle_time` [s]; point contact is linear in depth,
    so the two soles' depths under their shares of the weight add up to the depth of
    one sole under all of it."""
    key = (description_yaml(description), repr(servos), repr(plant_config),
           repr(simulator_config), com_height, half_step_width, friction,
           float(settle_time))
    if key not in _MEASURED:
        standing = build_standing_plant(description, servos, plant_config, com_height,
                                        half_step_width, GroundConfig(friction=friction))
        plant = standing.sim.plant
        simulator = make_simulator(standing.diagram, plant, standing.initial_q,
                                   simulator_config)
        simulator.AdvanceTo(settle_time)
        plant_context = plant.GetMyContextFromRoot(simulator.get_context())
        heights = [frame.CalcPoseInWorld(plant_context).translation()[2]
                   for frame in standing.sim.robot.sole_frames()]
        _MEASURED[key] = float(max(0.0, -sum(heights)))
    return _MEASURED[key]


_MEASURED = {}  # measure_sole_sink's key -> depth [m]: one settling run per process
