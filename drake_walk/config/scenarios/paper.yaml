# The paper's experiment (Choi, Kim and You, Sec. VI): these are also the defaults,
# spelled out here as a starting point for your own scenarios.
gait:
  step_period: 1.0                 # T [s]
  double_support_change_time: 0.1  # t_d [s]
  half_step_width: 0.09            # A [m]
  half_step_length: 0.1            # B [m]
  com_height: 0.687                # c_z [m]
controller:
  k_p: [3.0, 1.8]                  # ZMP gains, x and y [1/s]
  k_c: [6.6, 3.8]                  # CoM gains, x and y [1/s]
walk:
  steps: 10
