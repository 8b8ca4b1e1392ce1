# A tour steered by walk commands (footsteps made online, each change
# replanned exactly): forward 0.2 m/s for 4 s, turn in place at 0.3 rad/s for 4 s,
# sideways 0.05 m/s for 3 s, backward 0.1 m/s for 3 s, stop.
walk:
  commands:
    - {time: 1.0, forward: 0.2}
    - {time: 5.0, yaw_rate: 0.3}
    - {time: 9.0, lateral: 0.05}
    - {time: 12.0, forward: -0.1}
    - {time: 15.0}
