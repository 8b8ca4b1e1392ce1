description: >-
  An unknown tilted ground, -6 to +6 degrees about world x (a side slope) and about y
  (up or down hill), all 25 combinations, through the origin; the 10-step walk, the
  controller seeing the slope through the IMU-tilted CoM estimate only. Target: +-3
  degrees survive on every bundled robot.
grid:
  - field: ground.tilt_degrees[0]
    values: [-6.0, -3.0, 0.0, 3.0, 6.0]
  - field: ground.tilt_degrees[1]
    values: [-6.0, -3.0, 0.0, 3.0, 6.0]
plots:
  survival_map: ["ground.tilt_degrees[0]", "ground.tilt_degrees[1]"]
