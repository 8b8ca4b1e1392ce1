# Counter-phase arm swing: each hand leads, along the body's x, by 0.5 times the
# opposite foot's lead, so the arms' angular momentum about the vertical opposes the
# swing leg's and the support sole's free moment shrinks (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion:
    swing: {gain: 0.5}
