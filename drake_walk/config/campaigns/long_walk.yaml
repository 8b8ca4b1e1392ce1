description: >-
  A 100-step walk: final position error against the plan (target <= 2 % of the
  distance) and the drift of the CoM estimate.
scenario:
  walk: {steps: 100}
