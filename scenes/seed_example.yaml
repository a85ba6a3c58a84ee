# The seed's perception output, accepted as is: `detected_objects` (id -> class, color, position, size,
# confidence) plus an `environment_map`. Objects of fixed classes (table, tray, ...) default to fixed.
detected_objects:
  obj_1:
    class: cup
    color: red
    position: [0.45, 0.10, 0.05]
    size: [0.07, 0.07, 0.10]
    confidence: 0.95
  obj_2:
    class: cup
    color: blue
    position: [0.50, -0.15, 0.045]
    size: [0.07, 0.07, 0.09]
    confidence: 0.88
  obj_3:
    class: bottle
    color: green
    position: [0.35, 0.30, 0.11]
    size: [0.065, 0.065, 0.22]
    confidence: 0.91
  obj_4:
    class: tray
    color: grey
    position: [0.60, -0.35, 0.01]
    size: [0.30, 0.22, 0.02]
    confidence: 0.97
environment_map:
  frame: robot_base
  table_height: 0.0
  workspace_bounds: {x: [0.2, 0.8], y: [-0.5, 0.5], z: [0.0, 0.6]}
