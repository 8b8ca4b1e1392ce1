# Walking while the arms dance the robot's own dance (its description's `dance`): the
# kinematic resolver embeds the arms' motion in the CoM Jacobian as it embeds the
# swing leg, so the legs keep the CoM on its plan. Add `compensate: false` under
# arm_motion to see the walk without that (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion:
    robot_dance: true
