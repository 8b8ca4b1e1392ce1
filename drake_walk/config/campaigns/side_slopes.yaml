description: >-
  A known sideways ramp: from x = 0.43 m a 3 m strip of floor tilted -6 to +6 degrees
  about x, entered over the kerb its tilt makes; a 10-step walk, the soles landing
  rolled with it. Target: +-4 degrees survive with ZMP RMS <= 2 cm per axis.
scenario:
  walk:
    steps: 10
  ground:
    ramps:
      - {start: 0.43, length: 3.0, angle_degrees: 0.0, cross_angle_degrees: 4.0}
grid:
  - field: ground.ramps[0].cross_angle_degrees
    values: [-6.0, -4.0, -2.0, 2.0, 4.0, 6.0]
