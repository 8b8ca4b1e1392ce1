"""Dance: the arm motions of the paper's first experiment (Sec. VI, Fig. 5), as math.

- `arm_waves`: `DanceConfig` (a scenario section), `ArmJointWave` (one joint's wave,
  named by the robot's arm joint label), `ArmLayout` (how a robot's arm joints line up),
  `envelope` and `arm_motion` (joint positions and velocities against time).

The source system that plays them is `drake_walk.systems.ArmDanceSource`; the dance
diagram is `drake_walk.apps.dance`.
"""

from drake_walk.dance.arm_waves import (
    ArmJointWave,
    ArmLayout,
    DanceConfig,
    arm_motion,
    envelope,
)

from drake_walk.dance.hand_task import HandTask, hand_motion

__all__ = ["ArmJointWave", "ArmLayout", "DanceConfig", "arm_motion", "envelope",
           "HandTask", "hand_motion"]
