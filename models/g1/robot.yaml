# Unitree G1, 29 DOF (example-robot-data 6.0.0, installed by `pip install -e .`):
# 33.34 kg, legs 6 + 6, waist 3, arms 7 + 7. Every name below is the URDF's.
name: g1
# The model: a package:// URL (or a file path, relative to this file).
model: package://example-robot-data/robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
packages:
  # The URDFs say package://example-robot-data, but the distribution's package.xml
  # names example_robot_descriptions: register the folder by hand, as a folder inside
  # the installed Python distribution (or {name: ..., folder: /some/folder}).
  - {name: example-robot-data, distribution: example-robot-data,
     path: cmeel.prefix/share/example-robot-data}
body_center: pelvis  # the floating body
legs:  # left, then right; each joint chain from the body center outward
  - name: left_leg
    # hip pitch, roll and yaw (the last two tilted 10 deg), knee, ankle pitch, roll
    joints: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint,
             left_knee_joint, left_ankle_pitch_joint, left_ankle_roll_joint]
    # The sole frame: the center of the sole rectangle, on the sole plane, x forward,
    # as a body plus an offset (or `frame: NAME`, a frame the model has). G1's foot
    # touches through 4 spheres (r 5 mm, x -0.05..0.12, y +-0.025 heel, +-0.03 toe);
    # the rectangle is inscribed in them. Contact at its corners through our own
    # spheres (contact_sphere_radius), the foot's collision geometry left out.
    sole: {body: left_ankle_roll_link, position: [0.035, 0.0, -0.035],
           length: 0.17, width: 0.05, contact_sphere_radius: 0.005}
  - name: right_leg
    joints: [right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint,
             right_knee_joint, right_ankle_pitch_joint, right_ankle_roll_joint]
    sole: {body: right_ankle_roll_link, position: [0.035, 0.0, -0.035],
           length: 0.17, width: 0.05, contact_sphere_radius: 0.005}
arms:
  - name: left_arm
    joints: [left_shoulder_pitch_joint, left_shoulder_roll_joint,
             left_shoulder_yaw_joint, left_elbow_joint, left_wrist_roll_joint,
             left_wrist_pitch_joint, left_wrist_yaw_joint]
    hand: {body: left_wrist_yaw_link, position: [0.0415, 0.003, 0.0]}  # rubber hand
    # [rad], the standing posture's arm (G1's elbow is bent 90 deg at 0: 1.0 lowers
    # the forearm to ~30 deg forward of hanging).
    nominal_positions: [0.0, 0.2, 0.0, 1.0, 0.0, 0.0, 0.0]
    # -1 on the joints whose axis does not mirror with the arm (roll and yaw axes are
    # the same on both sides), so a dance wave moves both arms symmetrically.
    mirror_signs: [1, 1, 1, 1, 1, 1, 1]
  - name: right_arm
    joints: [right_shoulder_pitch_joint, right_shoulder_roll_joint,
             right_shoulder_yaw_joint, right_elbow_joint, right_wrist_roll_joint,
             right_wrist_pitch_joint, right_wrist_yaw_joint]
    hand: {body: right_wrist_yaw_link, position: [0.0415, -0.003, 0.0]}
    nominal_positions: [0.0, -0.2, 0.0, 1.0, 0.0, 0.0, 0.0]
    mirror_signs: [1, -1, -1, 1, -1, 1, -1]
# The joints of no limb, held at these angles [rad] by their servos.
held_joints: {waist_yaw_joint: 0.0, waist_roll_joint: 0.0, waist_pitch_joint: 0.0}
self_collision: false  # links collide with the ground, not with each other
# The standing posture's inverse kinematics starts here (knees bent: from straight
# legs it stalls at the stretched-knee singularity).
initial_guess: {left_hip_pitch_joint: -0.3, left_knee_joint: 0.6,
                left_ankle_pitch_joint: -0.3, right_hip_pitch_joint: -0.3,
                right_knee_joint: 0.6, right_ankle_pitch_joint: -0.3}
# The joint servos (Drake's PD actuators, the model's effort limits): [N m/rad],
# [N m s/rad] for leg, arm and held joints.
servos: {leg_kp: 10000.0, leg_kd: 200.0, arm_kp: 300.0, arm_kd: 10.0,
         held_kp: 1000.0, held_kd: 30.0}
# [m], the standing CoM height: the straight-leg CoM (0.703 m above the soles) less
# 5 % of the leg (0.656 m), knees bent 0.63 rad.
nominal_com_height: 0.670
# The walk that suits the robot (drake_walk.gait.GaitParameters): half the lateral
# distance of the feet, half a step, the step period [s], the CoM height. G1's sole is
# 0.17 x 0.05 m: with the feet under the hips (0.1185) the ZMP RMS error in y was
# 3.8 cm and the ankle pitch torque reached its limit; feet 0.16 m apart, 0.14 m steps
# of 1.0 s keep both ZMP errors under 10 % of the sole (10 steps: 1.41, 1.66 cm).
gait: {half_step_width: 0.08, half_step_length: 0.07, step_period: 1.0,
       double_support_change_time: 0.1, com_height: 0.670}
# The name of each arm joint by its place in the chain, for the dance.
arm_joint_labels: [shoulder_pitch, shoulder_roll, shoulder_yaw, elbow, wrist_roll,
                   wrist_pitch, wrist_yaw]
# The robot's own dance: q = nominal + envelope (offset + amplitude sin(2 pi t / period
# + phase)), per arm joint label, both arms (mirror_signs).
dance:
  - {joint: shoulder_pitch, offset: -0.5, amplitude: 0.5, period: 2.0,
     phase: -1.5707963267948966}
  - {joint: shoulder_roll, offset: 0.25, amplitude: 0.25, period: 2.0,
     phase: -1.5707963267948966}
  - {joint: shoulder_yaw, offset: 0.0, amplitude: 0.4, period: 1.6}
  - {joint: elbow, offset: -0.4, amplitude: 0.4, period: 2.0, phase: -1.5707963267948966}
