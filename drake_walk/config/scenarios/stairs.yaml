# Four stairs up (0.12 m rise, 0.25 m run) onto a landing, on the humanoid. The gait's
# step length fits the run (half_step_length = run / 2): every footstep lands on the
# middle of a tread; the CoM height follows the treads (drake_walk.gait.com_plan).
gait:
  com_height: 0.62     # lower than the default 0.687: the trailing leg reaches the next tread
  half_step_length: 0.125
walk:
  steps: 10
  step_height: 0.05
ground:
  stairs:
    - start: 1.0
      rise: 0.12
      run: 0.25
      count: 4
      direction: up
      landing: 1.5
