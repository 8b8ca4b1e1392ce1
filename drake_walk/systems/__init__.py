"""Systems: the blocks of the paper's Fig. 4 as Drake LeafSystems, with named ports.

Planners (time-driven, over an exact `drake_walk.gait.ZmpComPlan`):
- `FootstepZmpPlanner`: zmp_desired, support_phase.
- `ComPlanner`: com_desired, com_velocity_desired, com_acceleration_desired.
- `SwingFootPlanner`: each sole's pose and velocity, body_orientation_desired.

A planner steered by a walk command (it has the three planners' output ports):
- `CommandedFootstepPlanner`: footsteps a few steps ahead from `walk_command`, the
  exact ZMP/CoM replanned at each liftoff, the swing feet; `ScriptedWalkCommand` and
  `MeshcatWalkCommand` (sliders and keys) feed it.

Controller and resolver:
- `WalkingController`: Eq. (31), com_velocity_command from the CoM and ZMP errors.
- `KinematicResolver`: Eq. (14)-(27), joint servo commands from the CoM velocity
  command and the embedded limb motions.

What the robot measures:
- `ZmpEstimator` (zmp_measured from contact forces), `ZmpFilter`, `ComEstimator`
  (com_measured from joint encoders), `GroundContactMonitor` (non-sole contacts).

Sources and helpers of the runs:
- `ArmDanceSource` (the dance's arm references), `HandPoseSource` (a dance's hand
  pose task), `ArmMotionSource` and `WorldHandSource` (a walk's arm motion),
  `SoleWrenches` (the soles' contact wrenches about their centers of pressure), `ComRegulator` (the dance's CoM
  feedback), `FixedLegsCommand` (the dance without compensation), `BodyPush`.
- `SimplifiedBipedPlant`: the rolling-sphere plant of Sec. V (Eq. 30).

Each system's docstring lists its ports, their units and the paper's equations.
"""

from drake_walk.systems.arm_dance_source import ArmDanceSource
from drake_walk.systems.arm_motion_source import ArmMotionSource, WorldHandSource
from drake_walk.systems.body_push import BodyPush
from drake_walk.systems.com_estimator import ComEstimator
from drake_walk.systems.commanded_footstep_planner import CommandedFootstepPlanner
from drake_walk.systems.com_planner import ComPlanner
from drake_walk.systems.com_regulator import ComRegulator
from drake_walk.systems.fixed_legs_command import FixedLegsCommand
from drake_walk.systems.footstep_zmp_planner import FootstepZmpPlanner
from drake_walk.systems.ground_contact_monitor import GroundContactMonitor
from drake_walk.systems.hand_pose_source import HandPoseSource
from drake_walk.systems.kinematic_resolver import (
    KinematicResolver,
    connect_planned_limb_motions,
)
from drake_walk.systems.meshcat_walk_command import MeshcatWalkCommand
from drake_walk.systems.scripted_walk_command import ScriptedWalkCommand
from drake_walk.systems.simplified_biped import SimplifiedBipedPlant
from drake_walk.systems.sole_wrenches import SoleWrenches
from drake_walk.systems.swing_foot_planner import SwingFootPlanner
from drake_walk.systems.walking_controller import WalkingController
from drake_walk.systems.zmp_estimator import (
    MIN_NORMAL_FORCE,
    ZmpEstimator,
    zmp_on_ground,
)
from drake_walk.systems.zmp_filter import ZmpFilter

__all__ = [
    "ArmDanceSource", "BodyPush", "ComEstimator", "ComPlanner", "ComRegulator",
    "FixedLegsCommand", "FootstepZmpPlanner", "GroundContactMonitor", "HandPoseSource",
    "KinematicResolver", "connect_planned_limb_motions", "SimplifiedBipedPlant", "SwingFootPlanner",
    "WalkingController", "MIN_NORMAL_FORCE", "ZmpEstimator", "zmp_on_ground",
    "ZmpFilter", "CommandedFootstepPlanner", "MeshcatWalkCommand", "ScriptedWalkCommand",
    "ArmMotionSource", "WorldHandSource", "SoleWrenches",
]
