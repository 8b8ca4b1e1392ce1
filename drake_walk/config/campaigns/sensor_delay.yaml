description: >-
  Measurement delay: the joint encoders and the contact forces reach the estimators
  late (whole 5 ms control periods), the paper's 10-step walk.
grid:
  - field: sensors.delay
    values: [0.0, 0.005, 0.01, 0.02, 0.04]
