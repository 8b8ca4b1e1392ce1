# A known sideways ramp: from x = 0.43 m the floor is a 3 m strip tilted 4 degrees
# about x (rising toward the walker's left), entered over a small kerb (up 6 mm under
# the left sole, down 6 mm under the right). The soles land rolled with it, each at
# its own height; the CoM height follows their mean. The start fits every bundled
# robot's steps (none lands across the kerb).
#
#   drake-walk walk --scenario drake_walk/config/scenarios/sideways_ramp.yaml --out DIR
#   drake-walk walk --scenario drake_walk/config/scenarios/sideways_ramp.yaml --robot g1 --out DIR
walk:
  steps: 10
ground:
  ramps:
    - start: 0.43
      length: 3.0
      angle_degrees: 0.0
      cross_angle_degrees: 4.0
# The plan's multibody compensation and the three for the compliant ground
# (compensated.yaml), which the plan makes on the terrain's heights and tilts: on every
# bundled robot they bring the ZMP RMS error on +-8 degree ramps from 1.7-2.3 cm to
# 0.7-1.3 cm in x, and on stairs from 2.2-3.6 to 1.5-2.5 cm (docs/terrain.md).
planner:
  multibody_compensation: true
robot:
  sole_sink_compensation: true
  sole_tilt_compensation: true
controller:
  foot_force_difference_gain: 5.0e-5   # [m/(N s)]
  foot_force_difference_time_constant: 0.1  # [s]
