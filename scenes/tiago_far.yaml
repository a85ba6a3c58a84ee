# TIAGo in a room: the cup sits on a low (60 cm) table two metres ahead, far out of the arm's reach, and a cabinet
# stands on the floor beside the table. The robot must drive to the table first.
scene: tiago_far
robot: {name: tiago}
user: [0.5, -0.8, 1.0]
objects:
  - id: table
    class: table
    categories: [furniture, surface]
    color: brown
    position: [2.3, 0.0, 0.30]
    size: [0.7, 1.2, 0.60]
    confidence: 0.99
    fixed: true
  - id: cabinet
    class: cabinet
    categories: [furniture]
    color: white
    position: [2.1, 1.1, 0.45]
    size: [0.5, 0.5, 0.9]
    confidence: 0.98
    fixed: true
  - id: red_cup
    class: cup
    aliases: [mug]
    categories: [container, dishware]
    color: red
    position: [2.05, 0.2, 0.65]
    size: [0.07, 0.07, 0.10]
    confidence: 0.95
    weight: 0.25
