"""Dance: the arm motions of the paper's first experiment (Sec. VI, Fig. 5), as math.

- `arm_waves`: `ArmJointWave` (one joint's wave,
  named by the robot's arm joint label), `ArmLayout` (how a robot's arm joints line up),
  `envelope` and `arm_motion` (joint positions and velocities against time).
- `arm_swing`: the counter-phase arm swing of a walk (`foot_lead`, `swing_offsets`).
- `hand_ik`: an arm's differential inverse kinematics toward a hand pose (`arm_rates`,
  `pose_error`) and its `manipulability`.

The scenario's dance section is `drake_walk.config.DanceConfig`; the source system that
plays the motions is `drake_walk.systems.ArmDanceSource`; the dance diagram is
`drake_walk.builders.dance`.
"""

from drake_walk.dance.arm_waves import (
    ArmJointWave,
    ArmLayout,
    arm_motion,
    envelope,
)

from drake_walk.dance.hand_task import HandTask, hand_motion

__all__ = ["ArmJointWave", "ArmLayout", "arm_motion", "envelope",
           "HandTask", "hand_motion"]
