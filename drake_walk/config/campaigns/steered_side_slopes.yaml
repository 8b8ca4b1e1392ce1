description: >-
  The walk of steered_slopes.yaml (forward 0.12 m/s, then 0.1 m/s turning at 0.15
  rad/s, then forward, stop; 14 steps, steered by commands) across a known sideways
  ramp instead: from x = 0.62 m a 3 m strip tilted -4 to +4 degrees about x, entered
  over its kerb, on every bundled robot. The online planner rolls each landing with the
  strip (and pitches it, once the walk has turned) and replans the CoM's height at
  every liftoff; the compensations for the compliant ground are on. Target, as for a
  fixed plan on +-4 degree sideways ramps: every walk survives with ZMP RMS <= 2 cm per
  axis.
scenario:
  walk:
    commands:
      - {time: 1.0, forward: 0.12}
      - {time: 7.0, forward: 0.1, yaw_rate: 0.15}
      - {time: 10.0, forward: 0.12}
      - {time: 13.0}
  ground:
    ramps:
      - {start: 0.62, length: 3.0, angle_degrees: 0.0, cross_angle_degrees: 4.0}
  robot:
    sole_sink_compensation: true
    sole_tilt_compensation: true
  controller:
    foot_force_difference_gain: 5.0e-5
    foot_force_difference_time_constant: 0.1
grid:
  - field: robot.description
    texts: [humanoid, g1, talos, jvrc1]
  - field: ground.ramps[0].cross_angle_degrees
    values: [-4.0, -2.0, 2.0, 4.0]
