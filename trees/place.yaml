name: place
doc: Put an object on (or in) a destination, picking it up first if it is not already held.
params:
  target: {required: true, doc: id of the object to move}
  destination: {required: true, doc: id of the surface or container}
  placement: {default: "on", doc: "on or in"}
  spot: {default: "", doc: "x,y (scene frame) to set it down at, tried before the destination's centre"}
root:
  fallback:
    name: place_or_hold
    memory: true
    children:
      - sequence:
          name: place_steps
          memory: true
          children:
            - ground: {ref: $target, as: target}
            - ground: {ref: $destination, as: destination}
            - confidence: {}
            - hazard_free: {object: target, destination: destination}
            - placement_clear: {object: target, destination: destination, placement: $placement, at: $spot}
            # prove the whole motion (pick if needed, then place) before anything moves
            - fallback:
                name: pick_feasible
                memory: true
                children:
                  - holding: {object: target}
                  - sequence:
                      name: check_pick
                      memory: true
                      children:
                        - hand_free: {object: target}
                        - graspable: {object: target}
                        - payload_ok: {object: target}
                        - gripper_fits: {object: target}
                        - reachable: {object: target, for: grasp}
            - reachable: {object: target, for: place}
            - fallback:
                name: get_hold
                memory: true
                children:
                  - holding: {object: target}
                  - subtree: {tree: pick_up, params: {target: $target}}
            - safety:
                child:
                  timeout:
                    seconds: 30
                    child:
                      sequence:
                        name: place_motion
                        memory: true
                        children:
                          - move_to: {pose: pre_place, object: target}
                          - place: {object: target}
                          - release: {}
                          - retreat: {pose: retreat}
      - safety:
          child:
            hold_position: {}
