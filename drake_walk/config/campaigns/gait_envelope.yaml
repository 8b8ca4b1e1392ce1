description: >-
  Gait envelope: step length (twice gait.half_step_length) x step period, 10 steps;
  survival and ZMP/CoM RMS errors.
grid:
  - field: gait.half_step_length
    values: [0.05, 0.1, 0.15, 0.2, 0.25]
  - field: gait.step_period
    values: [0.6, 0.8, 1.0, 1.2]
plots:
  survival_map: [gait.half_step_length, gait.step_period]
