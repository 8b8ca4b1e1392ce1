# Walking along an arc: each step turns the path by 0.1 rad (the body follows the feet).
walk:
  steps: 10
  yaw_per_step: 0.1
