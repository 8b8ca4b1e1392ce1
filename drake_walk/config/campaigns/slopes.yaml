description: >-
  A known ramp along x, -10 to +10 degrees over 1 m from x = 0.62 m, the floor flat
  before and after it; the humanoid's 10-step walk, the soles landing tilted with the
  ramp. Target: +-5 degrees survive.
scenario:
  walk:
    steps: 10
  ground:
    ramps:
      - {start: 0.62, length: 1.0, angle_degrees: 5.0}
grid:
  - field: ground.ramps[0].angle_degrees
    values: [-10.0, -8.0, -5.0, -2.0, 2.0, 5.0, 8.0, 10.0]
