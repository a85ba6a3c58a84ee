# Franka Emika Panda (7-DoF arm with the Franka Hand), model from example-robot-data.
name: panda
doc: Franka Emika Panda, 7-DoF arm with the Franka Hand (parallel gripper, 8 cm stroke)
model:
  # paths inside example-robot-data's robots/ folder
  urdf: panda_description/urdf/panda.urdf
  srdf: panda_description/srdf/panda.srdf
end_effector: panda_hand_tcp     # tool centre point between the fingertips; z points out of the hand
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  max_opening_m: 0.08
  payload_kg: 3.0
home: default                    # an SRDF group_state, or a list of arm joint values (rad)
lock_joints: [panda_finger_joint1, panda_finger_joint2]   # held fixed during IK
base: [0.0, 0.0, 0.0]            # default placement in the scene frame (xyz [+ rpy]); scenes may override
shoulder: [0.0, 0.0, 0.333]      # centre of the reach sphere, base frame
reach_m: 0.95                    # no hand pose is further than this from the shoulder (sum of the link offsets: 0.948 m)
