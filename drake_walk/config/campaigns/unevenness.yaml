description: >-
  Uneven ground: under every footstep a tile of random height in [0, 5] mm and in
  [0, 10] mm (10 seeds each), the paper's 10-step walk; the tiles are unknown to the
  controller, which anchors each stance sole where it landed
  (robot.anchor_landed_sole). Target: at least 9 of 10 seeds survive at 1 cm.
scenario:
  ground: {unevenness: 0.005}
  robot: {anchor_landed_sole: true}
grid:
  - field: ground.unevenness
    values: [0.005, 0.01]
  - field: ground.seed
    linspace: [0, 9, 10]
