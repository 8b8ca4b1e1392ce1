# Counter-phase arm swing: each hand leads, along the body's x, by a gain times the
# opposite foot's lead, so the arms' angular momentum about the vertical opposes the
# swing leg's and the support sole's free moment shrinks. The gain is matched to the
# plan before the run (the one that best cancels the planned free moment; metrics.json
# shows it); give `gain` instead of `match_momentum` to fix it (docs/arm-motion.md).
walk:
  steps: 10
  arm_motion:
    swing: {match_momentum: true}
