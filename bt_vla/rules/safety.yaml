# Safety limits. The smaller of these and the robot config's own figures applies.
limits:
  payload_kg: 3.0                # heaviest object the arm may lift
  workspace:                     # box in the scene frame that the hand may enter (metres)
    min: [-0.9, -0.9, -0.05]
    max: [0.9, 0.9, 1.2]
  collision_clearance_m: 0.01    # least gap between a placed object and any other object
  arm_clearance_m: 0.005         # least gap between the robot (and what it holds) and any scene object
  gripper_margin_m: 0.005        # the gripper must open this much wider than the object
  velocity_scale: 0.5            # fraction of the URDF joint velocity limits used in motion
  unknown_weight_kg: 0.5         # assumed weight of an object whose weight perception did not give

# guards the `safety` decorator checks before its child starts and on every tick while it runs
guards: [estop, workspace, payload]

# default timeout (simulated seconds) of each action kind; a tree's `timeout` decorator may override
action_timeouts_s:
  default: 10.0
  move_to: 8.0
  open_gripper: 2.0
  close_gripper: 2.0
