# Carrying a load: both hands move 10 cm forward and 5 cm up from their nominal pose
# and stay there relative to the body center for the whole walk (their orientation
# held), resolved by each arm in its joint space and embedded in the CoM Jacobian.
walk:
  steps: 10
  arm_motion:
    start_time: 0.2
    ramp_time: 0.6
    hands:
      - {arm: left_arm, frame: body, offset: [0.10, 0.0, 0.05]}
      - {arm: right_arm, frame: body, offset: [0.10, 0.0, 0.05]}
