# Two red cups: "the red cup" is ambiguous (ask), "a red cup" is not (act on the best fit).
scene: two_red_cups
robot: {name: panda, base: [0.0, 0.0, 0.0]}
user: [0.9, -0.5, 0.9]
objects:
  - {id: table, class: table, categories: [furniture, surface], color: brown, position: [0.55, 0.0, -0.02],
     size: [0.8, 1.2, 0.04], confidence: 0.99, fixed: true}
  - {id: red_cup_left, class: cup, aliases: [mug], categories: [container], color: red,
     position: [0.45, 0.20, 0.05], size: [0.07, 0.07, 0.10], confidence: 0.93, weight: 0.25}
  - {id: red_cup_right, class: cup, aliases: [mug], categories: [container], color: red,
     position: [0.45, -0.20, 0.05], size: [0.07, 0.07, 0.10], confidence: 0.96, weight: 0.25}
  - {id: tray, class: tray, categories: [surface], color: grey, position: [0.60, 0.0, 0.01],
     size: [0.30, 0.22, 0.02], confidence: 0.97, weight: 0.4, fixed: true}
