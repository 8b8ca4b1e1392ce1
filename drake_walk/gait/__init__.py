"""Gait: the paper's Sec. III math, with no simulator in it.

- `parameters`: `GaitParameters` (the paper's Sec. VI values by default), `GRAVITY`,
  `natural_frequency`.
- `periodic`: the paper's periodic ZMP and CoM, exactly as Eq. (4)-(13) give them:
  `sagittal_offset` (K_x), `lateral_offset` (K_y), `periodic_reference`,
  `periodic_footsteps`.
- `footsteps`: footstep plans and their timeline: `FootstepPlan`, `Footstep`, `Side`,
  `SupportPhase`, `straight_walk`, `turning_walk`, `sideways_walk`,
  `footstep_plan_from_list`, `footstep_array`; soles at heights and tilted:
  `Footstep.z/roll/pitch`, `place_on_terrain`, `surface_tilt`.
- `com_plan`: the exact ZMP and CoM of any footstep plan, starting and stopping at
  rest, up and down with the soles' heights: `plan_zmp_and_com` -> `ZmpComPlan`.
- `load_share`: `load_share_left`, the left sole's share of the weight for a desired
  ZMP (all of it on the support sole in single support).
- `swing`: swing-foot trajectories: `SwingFootTrajectory`, `swing_trajectories`,
  `foot_state`; over steps with an edge margin, checked on a terrain height map by
  `swing_clearance` -> `SwingClearance`.
- `zmp_compensation`: the same plan for the desired ZMP plus a piecewise-linear offset
  (`plan_with_zmp_offset` -> `CompensatedPlan`), and the iteration that cancels a
  multibody ZMP error with it (`compensate_multibody_zmp` -> `CompensationResult`).
- `replanning`: the exact ZMP/CoM of new footsteps from the CoM state of the old plan
  (the ZMP offset in the support sole as the freedom): `replan_zmp_and_com` -> `Replan`,
  `continuity_jump`.
- `online_footsteps`: footsteps from a walk command (forward, lateral, yaw rate):
  `StepLimits`, `steps_ahead`, `integrate_pose`.
- `online_walk`: a walk made online, piece by piece: `OnlineWalkState`,
  `initial_walk_state`, `advance_walk`, `replan_walk`, `start_walk`, `WalkPiece`.
"""

from drake_walk.gait.com_plan import PlanSample, ZmpComPlan, plan_zmp_and_com
from drake_walk.gait.footsteps import (
    Footstep,
    FootstepPlan,
    PhaseKind,
    Side,
    SupportPhase,
    footstep_array,
    footstep_plan_from_list,
    place_on_terrain,
    sideways_walk,
    straight_walk,
    surface_tilt,
    turning_walk,
)
from drake_walk.gait.load_share import load_share_left
from drake_walk.gait.online_footsteps import StepLimits, integrate_pose, steps_ahead
from drake_walk.gait.online_walk import (
    OnlineWalkState,
    WalkPiece,
    advance_walk,
    initial_walk_state,
    replan_walk,
    start_walk,
)
from drake_walk.gait.parameters import GRAVITY, GaitParameters, natural_frequency
from drake_walk.gait.periodic import (
    PeriodicSample,
    lateral_offset,
    periodic_footsteps,
    periodic_reference,
    sagittal_offset,
)
from drake_walk.gait.replanning import Replan, continuity_jump, replan_zmp_and_com
from drake_walk.gait.swing import (
    FootSample,
    FootState,
    SwingClearance,
    SwingFootTrajectory,
    foot_state,
    swing_clearance,
    swing_trajectories,
)
from drake_walk.gait.zmp_compensation import (
    CompensatedPlan,
    CompensationResult,
    compensate_multibody_zmp,
    plan_with_zmp_offset,
)

__all__ = [
    "PlanSample", "ZmpComPlan", "plan_zmp_and_com", "Footstep", "FootstepPlan",
    "PhaseKind", "Side", "SupportPhase", "footstep_array", "footstep_plan_from_list",
    "sideways_walk", "straight_walk", "turning_walk", "GRAVITY", "GaitParameters",
    "natural_frequency", "PeriodicSample", "lateral_offset", "periodic_footsteps",
    "periodic_reference", "sagittal_offset", "FootSample", "FootState",
    "SwingFootTrajectory", "foot_state", "swing_trajectories", "load_share_left",
    "CompensatedPlan",
    "CompensationResult", "compensate_multibody_zmp", "plan_with_zmp_offset",
    "Replan", "continuity_jump", "replan_zmp_and_com", "StepLimits", "integrate_pose",
    "steps_ahead", "OnlineWalkState", "WalkPiece", "advance_walk", "initial_walk_state",
    "replan_walk", "start_walk", "place_on_terrain", "surface_tilt", "SwingClearance",
    "swing_clearance",
]
