# PAL Talos, reduced model (example-robot-data 6.0.0): 90.27 kg, legs 6 + 6, torso 2,
# arms 7 + 7, head 2, grippers 1 + 1.
name: talos
model: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
packages:
  - {name: example-robot-data, distribution: example-robot-data,
     path: cmeel.prefix/share/example-robot-data}
body_center: base_link
legs:
  - name: left_leg
    # hip yaw, roll, pitch, knee, ankle pitch, roll (intersecting hip axes)
    joints: [leg_left_1_joint, leg_left_2_joint, leg_left_3_joint,
             leg_left_4_joint, leg_left_5_joint, leg_left_6_joint]
    # The foot is one collision mesh; the rectangle is its flat bottom (hull vertices
    # within 2 mm of the lowest: 0.204 x 0.124).
    sole: {body: leg_left_6_link, position: [-0.005, 0.0, -0.1074],
           length: 0.20, width: 0.12, contact_sphere_radius: 0.005}
  - name: right_leg
    joints: [leg_right_1_joint, leg_right_2_joint, leg_right_3_joint,
             leg_right_4_joint, leg_right_5_joint, leg_right_6_joint]
    sole: {body: leg_right_6_link, position: [-0.005, 0.0, -0.1074],
           length: 0.20, width: 0.12, contact_sphere_radius: 0.005}
arms:
  # shoulder yaw, roll, arm yaw, elbow pitch, forearm yaw, wrist roll, pitch; the
  # nominal angles are the model's half_sitting (its SRDF) but the shoulder yaws at 0
  # (half_sitting's 0.26 rad is 0.26 from the joint limit) and the elbows bent 90 deg
  # (forearms forward): at half_sitting's -0.53 rad the hand's 6 x 7 Jacobian is close
  # to singular (smallest singular value 0.047, against 0.13 here) and a hand pose
  # task drives the arm into its singularity.
  - name: left_arm
    joints: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint,
             arm_left_5_joint, arm_left_6_joint, arm_left_7_joint]
    hand: {body: arm_left_7_link, position: [0.0, 0.0, -0.0637]}  # wrist F/T tool
    nominal_positions: [0.0, 0.173046, -0.0002, -1.6, 0.0, 0.0, 0.1]
    mirror_signs: [1, 1, 1, 1, 1, 1, 1]
  - name: right_arm
    joints: [arm_right_1_joint, arm_right_2_joint, arm_right_3_joint,
             arm_right_4_joint, arm_right_5_joint, arm_right_6_joint,
             arm_right_7_joint]
    hand: {body: arm_right_7_link, position: [0.0, 0.0, -0.0637]}
    nominal_positions: [0.0, -0.173046, 0.0002, -1.6, 0.0, 0.0, 0.1]
    mirror_signs: [-1, -1, -1, 1, -1, -1, 1]
held_joints: {torso_1_joint: 0.0, torso_2_joint: 0.0, head_1_joint: 0.0,
              head_2_joint: 0.0, gripper_left_joint: 0.0, gripper_right_joint: 0.0}
self_collision: false
initial_guess: {leg_left_3_joint: -0.4, leg_left_4_joint: 0.8, leg_left_5_joint: -0.4,
                leg_right_3_joint: -0.4, leg_right_4_joint: 0.8,
                leg_right_5_joint: -0.4}
servos: {leg_kp: 50000.0, leg_kd: 500.0, arm_kp: 5000.0, arm_kd: 100.0,
         held_kp: 3000.0, held_kd: 60.0}
# straight-leg CoM 0.928 m less 5 % of the 0.705 m leg
nominal_com_height: 0.893
gait: {half_step_width: 0.085, half_step_length: 0.10, step_period: 1.0,
       double_support_change_time: 0.1, com_height: 0.893}
arm_joint_labels: [shoulder_yaw, shoulder_roll, arm_yaw, elbow, forearm_yaw,
                   wrist_roll, wrist_pitch]
dance:
  - {joint: shoulder_roll, offset: 0.25, amplitude: 0.25, period: 2.0,
     phase: -1.5707963267948966}
  - {joint: arm_yaw, offset: 0.0, amplitude: 0.4, period: 1.6}
  - {joint: elbow, offset: 0.4, amplitude: 0.4, period: 2.0, phase: -1.5707963267948966}
