description: >-
  Model error: 50 simulated robots whose link masses and inertias are each scaled by a
  random factor in [0.9, 1.1] (one seed each); the controller keeps the nominal model.
  Target: >= 95 % survive the paper's 10-step walk.
scenario:
  model_error: {mass_scale: 0.1}
grid:
  - field: model_error.seed
    linspace: [0, 49, 50]
