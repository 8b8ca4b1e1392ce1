description: >-
  Known stairs, 4 risers of 0 to 0.18 m every 0.25 m, up and down, onto a landing;
  10 steps of the humanoid with its step length fitted to the run (half_step_length =
  run / 2) and its CoM lowered to 0.62 m so that the lower leg reaches the next tread.
  Rises the legs cannot reach are refused by preflight (an error row). Target: up and
  down to 0.12 m survive.
scenario:
  gait:
    com_height: 0.62
    half_step_length: 0.125
  walk:
    steps: 10
  ground:
    stairs:
      - {start: 1.0, rise: 0.12, run: 0.25, count: 4, direction: up, landing: 1.5}
grid:
  - field: ground.stairs[0].rise
    values: [0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18]
  - field: ground.stairs[0].direction
    texts: [up, down]
