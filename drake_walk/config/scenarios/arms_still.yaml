# The arms held still, as in every walk, with the soles' contact wrenches and the arms'
# references logged as a walk with arm motion logs them: the reference the arm-motion
# scenarios are measured against (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion: {}
