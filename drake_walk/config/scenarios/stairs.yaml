# Four stairs up (0.12 m rise, 0.25 m run) onto a landing, on the humanoid. The gait's
# step length fits the run (half_step_length = run / 2): every footstep lands on the
# middle of a tread; the CoM height follows the treads (drake_walk.gait.com_plan).
gait:
  com_height: 0.62     # lower than the default 0.687: the trailing leg reaches the next tread
  half_step_length: 0.125
walk:
  steps: 10
  step_height: 0.05
ground:
  stairs:
    - start: 1.0
      rise: 0.12
      run: 0.25
      count: 4
      direction: up
      landing: 1.5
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
