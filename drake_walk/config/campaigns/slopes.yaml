description: >-
  A known ramp along x, -10 to +10 degrees over 1 m from x = 0.43 m (a start that
  fits every bundled robot's steps), the floor flat before and after it; a 10-step
  walk, the soles landing tilted with the ramp. Target: +-8 degrees survive with ZMP
  RMS <= 2 cm per axis. Another robot: add `robot: {description: g1}` and its gait,
  or run `drake-walk walk --scenario ... --robot R` per angle (docs/terrain.md).
scenario:
  walk:
    steps: 10
  ground:
    ramps:
      - {start: 0.43, length: 1.0, angle_degrees: 5.0}
grid:
  - field: ground.ramps[0].angle_degrees
    values: [-10.0, -8.0, -5.0, -2.0, 2.0, 5.0, 8.0, 10.0]
