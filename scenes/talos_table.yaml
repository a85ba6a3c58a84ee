# TALOS standing at a table (soles on the floor, pelvis at 1.02 m): a cup to its right, a bottle to its
# left. Each is reached with the nearer arm: the one on its side.
scene: talos_table
robot: {name: talos}
user: [0.9, -0.6, 1.1]
objects:
  - id: table
    class: table
    categories: [furniture, surface]
    color: white
    position: [0.65, 0.0, 0.375]
    size: [0.6, 1.2, 0.75]
    confidence: 0.99
    fixed: true
  - id: red_cup
    class: cup
    aliases: [mug]
    categories: [container, dishware]
    color: red
    position: [0.45, -0.25, 0.80]
    size: [0.07, 0.07, 0.10]
    confidence: 0.95
    weight: 0.25
  - id: green_bottle
    class: bottle
    categories: [container]
    color: green
    position: [0.45, 0.25, 0.85]
    size: [0.06, 0.06, 0.20]
    confidence: 0.93
    weight: 0.6
  - id: tray
    class: tray
    categories: [surface, container]
    color: black
    position: [0.50, 0.0, 0.76]
    size: [0.25, 0.18, 0.02]
    confidence: 0.97
    fixed: true
