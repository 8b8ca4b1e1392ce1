# The paper's walk with a lateral push on the pelvis mid-walk: 200 N for 0.1 s along
# +y at t = 5 s (left single support). With the paper's feedback the robot walks on;
# with --feedforward-only it falls. 250 N topples it either way.
walk:
  steps: 10
  push:
    force: 200.0      # [N], along world +y
    start_time: 5.0   # [s]
    duration: 0.1     # [s]
