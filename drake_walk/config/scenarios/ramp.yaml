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
# The plan's multibody compensation and the three for the compliant ground
# (compensated.yaml), which the plan makes on the terrain's heights and tilts: on every
# bundled robot they bring the ZMP RMS error on +-8 degree ramps from 1.7-2.3 cm to
# 0.7-1.3 cm in x, and on stairs from 2.2-3.6 to 1.5-2.5 cm (docs/terrain.md).
planner:
  multibody_compensation: true
robot:
  sole_sink_compensation: true
  sole_tilt_compensation: true
controller:
  foot_force_difference_gain: 5.0e-5   # [m/(N s)]
  foot_force_difference_time_constant: 0.1  # [s]
