# An anvil on the table: graspable in size and reach, but far over the Panda's 3 kg payload.
scene: heavy_object
robot: {name: panda}
user: [0.9, -0.5, 0.9]
objects:
  - {id: table, class: table, color: brown, position: [0.55, 0.0, -0.02], size: [0.8, 1.2, 0.04],
     confidence: 0.99, fixed: true}
  - {id: anvil, class: anvil, categories: [tool], color: black, position: [0.45, 0.0, 0.04],
     size: [0.06, 0.15, 0.08], confidence: 0.97, weight: 25.0, attributes: {material: metal}}
  - {id: red_cup, class: cup, color: red, position: [0.40, 0.25, 0.05], size: [0.07, 0.07, 0.10],
     confidence: 0.95, weight: 0.25}
