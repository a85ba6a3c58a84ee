# A kitchen table in front of a Panda mounted at the table edge (robot base at the table-top height).
scene: kitchen
robot: {name: panda, base: [0.0, 0.0, 0.0]}
user: [0.9, -0.5, 0.9]
estop: false
objects:
  - id: table
    class: table
    categories: [furniture, surface]
    color: brown
    position: [0.55, 0.0, -0.02]
    size: [0.8, 1.2, 0.04]
    confidence: 0.99
    fixed: true
  - id: red_cup
    class: cup
    aliases: [mug]
    categories: [container, dishware]
    color: red
    position: [0.45, 0.10, 0.05]
    size: [0.07, 0.07, 0.10]
    confidence: 0.95
    weight: 0.25
    attributes: {material: ceramic, contents: coffee, caffeinated: true}
  - id: blue_cup
    class: cup
    aliases: [mug]
    categories: [container, dishware]
    color: blue
    position: [0.50, -0.15, 0.045]
    size: [0.07, 0.07, 0.09]
    confidence: 0.92
    weight: 0.2
    attributes: {material: plastic}
  - id: water_bottle
    class: bottle
    categories: [container, drink]
    color: blue
    position: [0.35, 0.30, 0.11]
    size: [0.065, 0.065, 0.22]
    confidence: 0.9
    weight: 0.6
    attributes: {material: plastic, contents: water}
  - id: tray
    class: tray
    categories: [surface]
    color: grey
    position: [0.60, -0.35, 0.01]
    size: [0.30, 0.22, 0.02]
    confidence: 0.97
    weight: 0.4
    fixed: true
