# A dance with a hand pose task on Talos's 7-DOF left arm:
#   python -m drake_walk.cli dance --robot talos --scenario models/talos/hand_task_dance.yaml --out DIR
# The left hand draws a 12 cm circle in the sagittal plane (x-z) every 2 s, its
# orientation held; the arm's null space pulls it to its nominal posture; the right
# arm dances Talos's own dance; the legs keep the CoM.
dance:
  duration: 8.0
  hand_task: {arm: left_arm, amplitude: [0.06, 0.0, 0.06],
              phase: [0.0, 0.0, 1.5707963267948966], period: 2.0}
