# Universal Robots UR5 (6-DoF) with the small parallel gripper of example-robot-data's ur5_gripper model.
name: ur5
doc: Universal Robots UR5, 6-DoF arm with a parallel gripper on tool0 (5.5 cm between the fingers)
model:
  urdf: ur_description/urdf/ur5_gripper.urdf
  srdf: ur_description/srdf/ur5_gripper.srdf
tool_frame:                      # the SRDF's gripper point: 5.5 cm out of tool0 along its z axis
  name: ur5_tcp
  parent: tool0
  xyz: [0.0, 0.0, 0.055]
end_effector: ur5_tcp
gripper:
  joints: []                     # the fingers are fixed boxes in this model; opening is simulated
  max_opening_m: 0.055
  payload_kg: 5.0
home: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]   # elbow up, tool pointing down
lock_joints: []
base: [0.0, 0.0, 0.0]
shoulder: [0.0, 0.0, 0.089159]   # shoulder_lift joint height above the base
reach_m: 1.0
