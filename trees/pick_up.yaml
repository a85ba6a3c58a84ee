name: pick_up
doc: Pick an object up from where it rests and hold it above its place.
params:
  target: {required: true, doc: id of the object to pick up}
root:
  fallback:
    name: pick_up_or_hold
    memory: true
    children:
      - sequence:
          name: pick_steps
          memory: true
          children:
            - ground: {ref: $target, as: target}
            - confidence: {}
            - hazard_free: {object: target}
            - fallback:
                name: held_or_pick
                memory: true
                children:
                  - holding: {object: target}     # already in the hand: nothing to do
                  - sequence:
                      name: pick
                      memory: true
                      children:
                        # prove it is safe and feasible before anything moves
                        - hand_free: {object: target}
                        - graspable: {object: target}
                        - payload_ok: {object: target}
                        - gripper_fits: {object: target}
                        - reachable: {object: target, for: grasp}
                        - safety:
                            child:
                              timeout:
                                seconds: 30
                                child:
                                  sequence:
                                    name: grasp_motion
                                    memory: true
                                    children:
                                      - open_gripper: {}
                                      - move_to: {pose: pre_grasp, object: target}
                                      - move_to: {pose: grasp, object: target}
                                      - close_gripper: {object: target}
                                      - lift: {object: target}
      # fail-safe: stop and hold still
      - safety:
          child:
            hold_position: {}
