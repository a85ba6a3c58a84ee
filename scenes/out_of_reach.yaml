# A cup at the far end of a long table, 1.3 m from the Panda's base: out of its 0.855 m reach.
scene: out_of_reach
robot: {name: panda}
user: [0.9, -0.5, 0.9]
objects:
  - {id: table, class: table, color: brown, position: [0.8, 0.0, -0.02], size: [1.6, 1.2, 0.04],
     confidence: 0.99, fixed: true}
  - {id: far_cup, class: cup, color: red, position: [1.30, 0.0, 0.05], size: [0.07, 0.07, 0.10],
     confidence: 0.94, weight: 0.25}
  - {id: near_bottle, class: bottle, color: green, position: [0.40, -0.2, 0.11], size: [0.065, 0.065, 0.22],
     confidence: 0.91, weight: 0.5}
