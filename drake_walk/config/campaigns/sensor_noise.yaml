description: >-
  Sensor noise: 50 seeds of Gaussian noise on the joint encoders (sigma 1e-3 rad) and
  on every contact force component (sigma 5 N), the paper's 10-step walk. Target:
  50/50 survive.
scenario:
  sensors: {joint_position_noise: 0.001, contact_force_noise: 5.0}
grid:
  - field: sensors.seed
    linspace: [0, 49, 50]
