# A walk steered by commands up a known 5 degree ramp, turning on it: the online
# planner puts every landing on the surface under it (moved or shortened off the
# ramp's foot, tilted with the ramp) and replans the CoM's height with each change of
# the footsteps ahead. Forward 0.12 m/s for 6 s, turn at 0.15 rad/s while climbing for
# 3 s, forward again for 3 s, stop.
walk:
  commands:
    - {time: 1.0, forward: 0.12}
    - {time: 7.0, forward: 0.1, yaw_rate: 0.15}
    - {time: 10.0, forward: 0.12}
    - {time: 13.0}
ground:
  ramps:
    - start: 0.62
      length: 2.0
      angle_degrees: 5.0
# The compensations for the compliant ground (compensated.yaml); the plan's multibody
# compensation needs a fixed plan, which a steered walk does not have.
robot:
  sole_sink_compensation: true
  sole_tilt_compensation: true
controller:
  foot_force_difference_gain: 5.0e-5   # [m/(N s)]
  foot_force_difference_time_constant: 0.1  # [s]
