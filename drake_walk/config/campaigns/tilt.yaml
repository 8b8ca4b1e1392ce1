description: >-
  A tilted ground: -2, 0 and +2 degrees about world x (a side slope) and about y (up
  or down hill), the paper's 10-step walk. Target: every +-2 degree tilt survives.
grid:
  - field: ground.tilt_degrees[0]
    values: [-2.0, 0.0, 2.0]
  - field: ground.tilt_degrees[1]
    values: [-2.0, 0.0, 2.0]
plots:
  survival_map: ["ground.tilt_degrees[0]", "ground.tilt_degrees[1]"]
