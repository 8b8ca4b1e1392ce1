description: >-
  Uneven ground: under every footstep a tile of random height in [0, 5] mm (10
  seeds), the paper's 10-step walk.
scenario:
  ground: {unevenness: 0.005}
grid:
  - field: ground.seed
    linspace: [0, 9, 10]
