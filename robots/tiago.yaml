# PAL Robotics TIAGo mobile manipulator: differential-drive base, torso lift and a 7-DoF arm with the
# Hey5 hand (its finger joints locked; the grasp is simulated as a parallel grasp at the palm).
name: tiago
doc: PAL Robotics TIAGo, mobile base + torso lift + 7-DoF arm; drives closer when an object is out of reach
model:
  urdf: tiago_description/robots/tiago.urdf
joints: [torso_lift_joint, arm_1_joint, arm_2_joint, arm_3_joint, arm_4_joint, arm_5_joint, arm_6_joint,
         arm_7_joint]
tool_frame:                      # z = approach direction (hand_grasping_frame's x axis), 7 cm out from the
  name: tiago_tcp                # palm so the open fingers stay clear of the table under a top grasp
  parent: hand_grasping_frame
  xyz: [0.07, 0.0, 0.0]
  rpy: [0.0, 1.5707963267948966, 0.0]
end_effector: tiago_tcp
gripper: {joints: [], max_opening_m: 0.09, payload_kg: 2.0}
home: [0.15, 0.20, -1.34, -0.20, 1.94, -1.57, 1.37, 0.0]   # torso 15 cm up, arm tucked (PAL's home)
base: [0.0, 0.0, 0.0]            # base_footprint on the floor
shoulder: [0.093, 0.014, 0.9125] # arm_1 joint with the torso half way up
reach_m: 1.1                     # sampled maximum 1.058 m (40,000 poses, torso included) plus a margin
mobile_base:
  standoff_m: 0.6                # stop with the object this far from the base centre, straight ahead
  footprint_radius_m: 0.3        # keep the base this far from furniture on the floor
  speed_mps: 0.3
  turn_speed_radps: 0.6
  max_travel_m: 5.0
