description: >-
  Closed-loop gain map on the humanoid, lateral axis (k_p[1] x k_c[1], x at the
  paper's): survival beside the exact stability region of the simplified model,
  0 < k_p < k_c (drake_walk.control.gains.exactly_stable), 10 steps.
scenario:
  controller: {allow_unstable_gains: true}
grid:
  - field: controller.k_p[1]
    values: [0.5, 1.8, 3.5, 5.0, 7.0]
  - field: controller.k_c[1]
    values: [1.0, 2.5, 3.8, 6.0, 9.0]
plots:
  survival_map: ["controller.k_p[1]", "controller.k_c[1]"]
