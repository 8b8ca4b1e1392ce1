description: >-
  A walk steered by commands up (or down) a known ramp along x and turning on it:
  scenarios/steered_ramp.yaml (forward 0.12 m/s, then 0.1 m/s turning at 0.15 rad/s,
  then forward, stop; 14 steps) on every bundled robot, the ramp -8 to +8 degrees over
  2 m from x = 0.62 m. The online planner puts each landing on the ramp and replans the
  CoM's height at every liftoff; the compensations for the compliant ground are on
  (the plan's multibody compensation needs a fixed plan). G1 walks with its CoM at
  0.64 m, as in slopes.yaml: at its own 0.67 m it falls on the +8 degree ramp (12 of
  13 landings). Target, as for a fixed plan on +-8 degree ramps: every walk survives
  with ZMP RMS <= 2 cm per axis.
scenario:
  walk:
    commands:
      - {time: 1.0, forward: 0.12}
      - {time: 7.0, forward: 0.1, yaw_rate: 0.15}
      - {time: 10.0, forward: 0.12}
      - {time: 13.0}
  ground:
    ramps:
      - {start: 0.62, length: 2.0, angle_degrees: 5.0}
  robot:
    sole_sink_compensation: true
    sole_tilt_compensation: true
  controller:
    foot_force_difference_gain: 5.0e-5
    foot_force_difference_time_constant: 0.1
grid:
  - field: robot.description
    texts: [humanoid, g1, talos, jvrc1]
  - field: ground.ramps[0].angle_degrees
    values: [-8.0, -5.0, 5.0, 8.0]
per_robot:
  g1: {gait: {com_height: 0.64}}
