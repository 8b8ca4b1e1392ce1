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
