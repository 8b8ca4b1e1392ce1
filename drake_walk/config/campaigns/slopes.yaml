description: >-
  A known ramp along x, -10 to +10 degrees over 1 m from x = 0.43 m (a start that
  fits every bundled robot's steps), the floor flat before and after it; a 10-step
  walk on every bundled robot, the soles landing tilted with the ramp, with the
  plan's multibody compensation and the three for the compliant ground
  (scenarios/compensated.yaml), which the plan makes on the ramp's heights and tilts.
  G1 walks with its CoM 3 cm lower than its own 0.67 m: at 0.67 m its trailing leg
  straightens to the knee's limit on the +8 degree ramp and it falls. Target: +-8
  degrees survive with ZMP RMS <= 2 cm per axis.
scenario:
  walk:
    steps: 10
  ground:
    ramps:
      - {start: 0.43, length: 1.0, angle_degrees: 5.0}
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
  - field: ground.ramps[0].angle_degrees
    values: [-10.0, -8.0, -5.0, -2.0, 2.0, 5.0, 8.0, 10.0]
per_robot:
  g1: {gait: {com_height: 0.64}}
