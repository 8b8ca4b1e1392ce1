description: >-
  The largest stair rise the humanoid climbs, up and down: 4 risers every 0.25 m onto
  a 1.5 m landing, 10 steps with the step length fitted to the run and the CoM at
  0.62 m, the rise found by bisection to 1 cm on [0, 0.18] m (a rise the legs cannot
  reach is refused by preflight and counts as not climbed). Another robot: set
  robot.description and its gait.com_height (docs/terrain.md gives each robot's).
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
  - field: ground.stairs[0].direction
    texts: [up, down]
bisect: {field: "ground.stairs[0].rise", low: 0.0, high: 0.18, tolerance: 0.01}
