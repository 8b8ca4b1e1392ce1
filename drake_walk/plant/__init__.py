"""Plant: the simulated robot, a MultibodyPlant on the ground with joint servos.

- `simulated_robot`: `add_simulated_robot(builder, description, servos, plant_config,
  ground)` -> `SimulatedRobot` (the plant, its SceneGraph and the robot's handles),
  `make_simulator` (a Simulator under a SimulatorConfig, the plant at a posture).
- `ground`: `add_ground`, the floor as collision geometry (flat, tilted, uneven tiles).
- `disturbances`: pushes, model error, sensor noise and delay put into a diagram.
- `servo_command_hold`: `add_servo_command_hold`, the resolver's joint commands to the
  servos through a first-order hold (C++ primitives).
- `servo_feedforward`: `ServoFeedforward`, the servos' static torque for gravity and
  the planned ground reaction.
- `standing`: `build_standing_plant` -> `StandingPlant`, the robot alone, its servos
  holding the nominal posture.
- `sole_sink`: `measure_sole_sink`, how deep a sole sinks into the ground under the
  robot's weight (what the resolver's sole-sink compensation commands).
"""

from drake_walk.plant.servo_command_hold import add_servo_command_hold
from drake_walk.plant.servo_feedforward import ServoFeedforward, load_share_left
from drake_walk.plant.sole_sink import measure_sole_sink
from drake_walk.plant.ground import GROUND_FRICTION, add_ground
from drake_walk.plant.simulated_robot import (
    SimulatedRobot,
    add_simulated_robot,
    make_simulator,
)
from drake_walk.plant.standing import StandingPlant, build_standing_plant

__all__ = [
    "add_servo_command_hold", "ServoFeedforward", "load_share_left", "GROUND_FRICTION",
    "SimulatedRobot", "add_ground", "add_simulated_robot", "make_simulator",
    "measure_sole_sink", "StandingPlant", "build_standing_plant",
]
