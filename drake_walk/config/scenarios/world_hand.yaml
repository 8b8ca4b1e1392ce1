# The left hand held in the world frame: its nominal world orientation kept while it
# rides the planned CoM, 8 cm forward and 5 cm up from its nominal position (eased in
# from 0.2 s over 0.6 s). The resolver embeds it as an end-point motion, Eq. (19) with
# its coupling to the support leg (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion:
    start_time: 0.2
    ramp_time: 0.6
    hands:
      - {arm: left_arm, frame: world, offset: [0.08, 0.0, 0.05]}
