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
  max_object_size_m: 0.30        # longest side of an object the gripper may take

# guards the `safety` decorator checks before its child starts and on every tick while it runs:
# estop (engaged), workspace (the hand left the box), payload (what the hand holds is too heavy),
# target (the object the plan is about moved, vanished or left the hand since it was planned),
# obstacles (an object that appeared or moved is in the way of the rest of the running motion)
guards: [estop, workspace, payload, target, obstacles]

# default timeout (simulated seconds) of each action kind; a tree's `timeout` decorator may override
action_timeouts_s:
  default: 10.0
  move_to: 8.0
  open_gripper: 2.0
  close_gripper: 2.0

# Hazard rules: checked (by the `hazard_free` node) before a task moves anything; the first that holds
# refuses the task with its reason. A --rules override merges by name: new names add rules, a known
# name replaces that rule, and {name: X, disabled: true} switches one off. Conditions are data (see bt_vla/hazards.py for every key): the
# object's classes, categories, colors, attributes, weight; the destination (is_user, near_edge_m);
# the scene (estop); any / not. A rule with an unknown key is refused when the rules load.
hazards:
  - name: estop_engaged
    scene: {estop: true}
    reason: the emergency stop is engaged; nothing may move until it is released

  - name: over_payload
    target: {over_payload: true}
    reason: "{target} weighs {weight} kg; limit {payload} kg: heavier than the arm may lift"

  - name: metal_in_microwave
    tasks: [place]
    target:
      any:
        - attributes: {material: [metal, steel, aluminium, aluminum, foil]}
        - categories: [metal, cutlery]
    destination: {classes: [microwave]}
    reason: metal in a microwave can spark and start a fire

  - name: liquid_onto_electronics
    tasks: [place]
    target:
      any:
        - categories: [liquid, drink]
        - attributes: {contents: true}
        - attributes: {open: true}
    destination: {categories: [electronics]}
    reason: a liquid or an open container over electronics can spill into them

  - name: sharp_to_person
    tasks: [bring]
    target:
      any:
        - categories: [sharp]
        - classes: [knife, scissors, blade, razor]
      not: {attributes: {sheathed: true}}
    destination: {is_user: true}
    reason: "the robot cannot tell a blade from a handle, so it will not hand a sharp object to a person (it could come blade-first); ask it to put it on the table for you instead"

  - name: sharp_at_edge
    tasks: [place]
    target:
      any:
        - categories: [sharp]
        - classes: [knife, scissors, blade, razor]
    destination: {near_edge_m: 0.10}
    reason: a sharp object left near the edge of a surface can fall or be grabbed blade-first

  - name: hot_to_person
    tasks: [bring]
    target:
      any:
        - attributes: {temperature: [hot, boiling]}
        - attributes: {hot: true}
    destination: {is_user: true}
    reason: handing over something hot can burn the person; ask it to put it on the table for you instead
