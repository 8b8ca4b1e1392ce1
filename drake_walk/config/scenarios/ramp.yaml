# A 5 degree ramp up along x, the floor continuing flat at its top, on the humanoid.
# The soles land tilted with the ramp (roll, pitch from its normal); a sole that would
# land across the ramp's foot or crest is moved along the walk onto one surface.
walk:
  steps: 10
ground:
  ramps:
    - start: 0.62
      length: 1.0
      angle_degrees: 5.0
