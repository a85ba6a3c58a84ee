name: grab_unguarded
doc: A tree whose gripper action is not under a safety decorator (the loader must refuse it).
params:
  target: {required: true}
root:
  fallback:
    memory: true
    children:
      - sequence:
          memory: true
          children:
            - ground: {ref: $target}
            - reachable: {for: grasp}
            - close_gripper: {object: target}
      - safety:
          child:
            hold_position: {}
