name: bring
doc: Bring an object to the person (the scene's user point) and hand it over.
params:
  target: {required: true, doc: id of the object to bring}
root:
  fallback:
    name: bring_or_hold
    memory: true
    children:
      - sequence:
          name: bring_steps
          memory: true
          children:
            - ground: {ref: $target, as: target}
            - ground: {ref: user, as: user}
            - confidence: {}
            - hazard_free: {object: target, destination: user}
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
            - reachable: {object: target, for: handover}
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
                        name: handover_motion
                        memory: true
                        children:
                          - move_to: {pose: handover, object: target}
                          - hand_over: {}
                          - retreat: {pose: retreat}
      - safety:
          child:
            hold_position: {}
