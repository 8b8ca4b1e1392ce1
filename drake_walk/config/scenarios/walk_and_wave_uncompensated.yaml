# walk_and_wave.yaml with the arms' motion left out of the resolver's CoM equation:
# the arms dance, the legs do not make room for them, and only the walking
# controller's feedback on the measured CoM and ZMP holds the walk (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion:
    robot_dance: true
    compensate: false
