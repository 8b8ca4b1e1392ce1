# The paper's walk with every compensation on (docs/design/compensations.md, "all"):
# the plan made for the whole robot's ZMP instead of a rolling sphere's, and three for
# the compliant ground. With them the ZMP RMS error compared at each plant step's start
# is 0.43-0.66 cm in x and 0.54-0.74 cm in y on every bundled robot (0.8 cm target),
# against 1.23-1.61 and 1.05-1.43 cm without. They cost ~1 s of planning and
# 0.4-1.3 s of sink measurement per run and 7-15 % of the simulation's speed, which is
# why they are not the defaults (docs/design/compensations.md). For a fixed
# footstep plan: a steered walk refuses the plan's compensation (drop `planner`).
#
#   drake-walk walk --scenario drake_walk/config/scenarios/compensated.yaml --out runs/walk_c
#   drake-walk walk --scenario drake_walk/config/scenarios/compensated.yaml --robot g1 --out ...
planner:
  multibody_compensation: true         # drake_walk.gait.zmp_compensation
robot:
  sole_sink_compensation: true         # drake_walk.plant.sole_sink
  sole_tilt_compensation: true         # drake_walk.kinematics.sole_tilt (the IMU)
controller:
  foot_force_difference_gain: 5.0e-5   # [m/(N s)], drake_walk.control.foot_force_difference
  foot_force_difference_time_constant: 0.1  # [s]
