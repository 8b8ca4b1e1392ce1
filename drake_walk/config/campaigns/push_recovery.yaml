description: >-
  Push recovery: the largest 0.1 s push on the body center survived, found by
  bisection to 5 N on [0, 400] N, for 8 directions x 10 phases of a step (the
  fourth step of six), with the controller's feedback and with feed-forward only.
  1600 cells x about 8 probes: hours on 2 cores; a cluster's job.
scenario:
  walk:
    steps: 6
    push: {duration: 0.1, start_phase: 0.0, phase_step: 3}
grid:
  - field: walk.push.direction_degrees
    linspace: [0.0, 315.0, 8]
  - field: walk.push.start_phase
    linspace: [0.0, 0.9, 10]
feedforward_only: [false, true]
bisect: {field: walk.push.force, low: 0.0, high: 400.0, tolerance: 5.0}
plots:
  survival_map: [walk.push.direction_degrees, walk.push.start_phase]
  polar_angle: walk.push.direction_degrees
  polar_series: walk.push.start_phase
