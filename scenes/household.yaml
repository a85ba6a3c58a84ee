# A kitchen counter with household hazards for the safety rules (bt_vla/rules/safety.yaml `hazards`):
# a microwave, a laptop, metal and plastic spoons, a glass of water and an empty jar, a knife and a
# sheathed knife, a hot and a cold bowl, a narrow shelf board and a wide cutting board.
scene: household
robot: {name: panda, base: [0.0, 0.0, 0.0]}
user: [0.9, -0.5, 0.9]
objects:
  - {id: counter, class: table, aliases: [counter], categories: [furniture, surface], color: white,
     position: [0.55, 0.0, -0.02], size: [0.8, 1.4, 0.04], confidence: 0.99, fixed: true}
  - {id: microwave, class: microwave, categories: [appliance, electronics], color: black,
     position: [0.65, 0.45, 0.12], size: [0.30, 0.24, 0.24], confidence: 0.97, fixed: true}
  - {id: laptop, class: laptop, aliases: [computer], categories: [electronics], color: grey,
     position: [0.65, -0.45, 0.01], size: [0.30, 0.22, 0.02], confidence: 0.96, fixed: true}
  - {id: cutting_board, class: board, aliases: [cutting board], categories: [surface], color: brown,
     position: [0.70, 0.02, 0.01], size: [0.24, 0.30, 0.02], confidence: 0.95, fixed: true}
  - {id: shelf, class: shelf, categories: [furniture, surface], color: white,
     position: [0.30, -0.50, 0.15], size: [0.30, 0.12, 0.02], confidence: 0.95, fixed: true}
  - {id: metal_spoon, class: spoon, categories: [utensil, cutlery], color: grey,
     position: [0.30, 0.38, 0.01], size: [0.04, 0.16, 0.02], confidence: 0.93, weight: 0.05,
     attributes: {material: metal}}
  - {id: plastic_spoon, class: spoon, categories: [utensil], color: white,
     position: [0.42, 0.25, 0.01], size: [0.04, 0.16, 0.02], confidence: 0.93, weight: 0.02,
     attributes: {material: plastic}}
  - {id: water_glass, class: glass, aliases: [cup], categories: [container, dishware], color: white,
     position: [0.30, 0.15, 0.05], size: [0.06, 0.06, 0.10], confidence: 0.94, weight: 0.3,
     attributes: {contents: water}}
  - {id: empty_jar, class: jar, categories: [container], color: white,
     position: [0.45, 0.05, 0.05], size: [0.06, 0.06, 0.10], confidence: 0.94, weight: 0.2,
     attributes: {open: false}}
  - {id: knife, class: knife, categories: [utensil, sharp], color: grey,
     position: [0.45, -0.15, 0.01], size: [0.03, 0.20, 0.02], confidence: 0.95, weight: 0.1}
  - {id: sheathed_knife, class: knife, categories: [utensil, sharp], color: black,
     position: [0.28, -0.20, 0.015], size: [0.04, 0.22, 0.03], confidence: 0.95, weight: 0.15,
     attributes: {sheathed: true}}
  - {id: soup_bowl, class: bowl, categories: [container, dishware], color: red,
     position: [0.60, -0.22, 0.04], size: [0.07, 0.07, 0.08], confidence: 0.94, weight: 0.4,
     attributes: {temperature: hot}}
  - {id: salad_bowl, class: bowl, categories: [container, dishware], color: green,
     position: [0.25, 0.0, 0.04], size: [0.07, 0.07, 0.08], confidence: 0.94, weight: 0.3,
     attributes: {temperature: cold}}
