# PAL Robotics TALOS humanoid, standing in its half-sitting posture: legs, head and the grippers' finger
# joints stay locked; each arm moves together with the two torso joints and has its own end effector.
name: talos
doc: PAL Robotics TALOS humanoid; legs locked in half-sitting, torso plus the arm nearer the object
model:
  urdf: talos_data/robots/talos_reduced.urdf
  srdf: talos_data/srdf/talos.srdf
home: half_sitting
base: [0.0, 0.0, 1.01927]        # the pelvis (base_link) above the floor in half-sitting: soles at z = 0
arms:
  - name: left
    joints: [torso_1_joint, torso_2_joint, arm_left_1_joint, arm_left_2_joint, arm_left_3_joint,
             arm_left_4_joint, arm_left_5_joint, arm_left_6_joint, arm_left_7_joint]
    tool_frame:                  # the SRDF's grasp point, 13 cm out of the gripper; z = approach direction
      name: left_tcp
      parent: gripper_left_base_link
      xyz: [0.0, 0.0, -0.13]
      rpy: [0.0, 3.141592653589793, 0.0]
    end_effector: left_tcp
    gripper: {joints: [gripper_left_joint], max_opening_m: 0.10, payload_kg: 3.0}
    shoulder: [0.0, 0.0, 0.0722]   # torso_2 joint: every pose of this arm and the torso is within reach_m of it
    reach_m: 1.2                 # sampled maximum 1.165 m (40,000 poses) plus a margin
  - name: right
    joints: [torso_1_joint, torso_2_joint, arm_right_1_joint, arm_right_2_joint, arm_right_3_joint,
             arm_right_4_joint, arm_right_5_joint, arm_right_6_joint, arm_right_7_joint]
    tool_frame:
      name: right_tcp
      parent: gripper_right_base_link
      xyz: [0.0, 0.0, -0.13]
      rpy: [0.0, 3.141592653589793, 0.0]
    end_effector: right_tcp
    gripper: {joints: [gripper_right_joint], max_opening_m: 0.10, payload_kg: 3.0}
    shoulder: [0.0, 0.0, 0.0722]
    reach_m: 1.2                 # sampled maximum 1.165 m (40,000 poses) plus a margin
