description: >-
  A known sideways ramp: from x = 0.43 m a 3 m strip of floor tilted -6 to +6 degrees
  about x, entered over the kerb its tilt makes; a 10-step walk on every bundled
  robot, the soles landing rolled with it, with the plan's multibody compensation and
  the three for the compliant ground (scenarios/compensated.yaml). Target: +-4
  degrees survive with ZMP RMS <= 2 cm per axis.
scenario:
  walk:
    steps: 10
  ground:
    ramps:
      - {start: 0.43, length: 3.0, angle_degrees: 0.0, cross_angle_degrees: 4.0}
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
  - field: ground.ramps[0].cross_angle_degrees
    values: [-6.0, -4.0, -2.0, 2.0, 4.0, 6.0]
