description: >-
  Ground friction 0.5 and 0.3 (the default ground has 1.0), the paper's 10-step walk.
  Target: 0.5 survives.
grid:
  - field: ground.friction
    values: [0.5, 0.3]
