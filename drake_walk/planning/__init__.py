"""Planning: a scenario's gait plan, and the plan checked and compensated against the
whole robot's multibody ZMP.

- `gait_plan`: `make_footstep_plan` and `make_gait_plan`, the scenario's footsteps and
  their exact ZMP/CoM plan (compensated when `planner.multibody_compensation`).
- `multibody_plan`: the multibody ZMP of a plan (the resolver fed the plan, Drake's
  spatial momentum differentiated along it) and the plan compensated for it
  (`multibody_zmp_of_plan`, `compensated_plan`).
- `resolved_plan`: `resolve_plan`, the resolver's ticks over a plan in a plain loop
  (the same q(t) as the Simulator's to round-off, at a fraction of the cost).
- `arm_plan`: a walk's arm motion as a plan (its ArmMotionSource, its references
  played before the run, the arms' manipulability); `arm_swing_gain`: the swing gain
  that cancels the plan's support-sole free moment.
"""

from drake_walk.planning.gait_plan import make_footstep_plan, make_gait_plan

__all__ = ["make_footstep_plan", "make_gait_plan"]
