description: >-
  A first campaign (a few minutes on 2 workers): 4-step walks at three step periods,
  pushed sideways mid-step with 0, 100 or 200 N for 0.1 s.
scenario:
  walk:
    steps: 4
    push: {direction_degrees: 90.0, start_phase: 0.5, phase_step: 2, duration: 0.1}
grid:
  - field: gait.step_period
    values: [0.8, 1.0, 1.2]
  - field: walk.push.force
    values: [0.0, 100.0, 200.0]
