description: >-
  The largest stair rise each bundled robot climbs, up and down: 4 risers every 0.25 m
  onto a 1.5 m landing, 10 steps with the step length fitted to the run and the CoM
  lowered where the legs need it to reach, the rise found by bisection to 1 cm on
  [0, 0.18] m (a rise the walk command refuses, beyond the legs' reach or the robot's
  checks, counts as not climbed). With the plan's multibody compensation and the
  three for the compliant ground (scenarios/compensated.yaml), as scenarios/stairs.yaml.
scenario:
  gait:
    half_step_length: 0.125
  walk:
    steps: 10
  ground:
    stairs:
      - {start: 1.0, rise: 0.12, run: 0.25, count: 4, direction: up, landing: 1.5}
  planner:
    multibody_compensation: true
  robot:
    sole_sink_compensation: true
    sole_tilt_compensation: true
  controller:
    foot_force_difference_gain: 5.0e-5
    foot_force_difference_time_constant: 0.1
grid:
  - field: robot.description
    texts: [humanoid, g1, talos, jvrc1]
  - field: ground.stairs[0].direction
    texts: [up, down]
per_robot:
  humanoid: {gait: {com_height: 0.62}}
  g1: {gait: {com_height: 0.60}}
  talos: {gait: {com_height: 0.80}}
bisect: {field: "ground.stairs[0].rise", low: 0.0, high: 0.18, tolerance: 0.01}
