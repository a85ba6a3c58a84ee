# A breakfast table with many things to talk about: fruit, dishes of different materials and sizes, a knife,
# a sponge, drinks. Everything movable is within the Panda's reach; the user sits across the table.
scene: breakfast
robot: {name: panda, base: [0.0, 0.0, 0.0]}
user: [1.0, 0.0, 0.8]
objects:
  - {id: table, class: table, categories: [furniture, surface], color: white, position: [0.55, 0.0, -0.02],
     size: [0.9, 1.3, 0.04], confidence: 0.99, fixed: true}
  - {id: tray, class: tray, categories: [surface], color: grey, position: [0.62, -0.38, 0.01],
     size: [0.30, 0.22, 0.02], confidence: 0.97, fixed: true}
  - {id: coffee_mug, class: cup, aliases: [mug], categories: [container, dishware], color: red,
     position: [0.40, 0.30, 0.05], size: [0.07, 0.07, 0.10], confidence: 0.95, weight: 0.3,
     attributes: {material: ceramic, contents: coffee, caffeinated: true, hot: true}}
  - {id: glass_cup, class: cup, aliases: [glass], categories: [container, dishware], color: white,
     position: [0.40, 0.05, 0.045], size: [0.06, 0.06, 0.09], confidence: 0.9, weight: 0.2,
     attributes: {material: glass, contents: water}}
  - {id: small_cup, class: cup, categories: [container, dishware], color: blue,
     position: [0.50, -0.20, 0.03], size: [0.05, 0.05, 0.06], confidence: 0.93, weight: 0.1,
     attributes: {material: plastic}}
  - {id: apple, class: apple, categories: [fruit, food, snack], color: red, position: [0.35, -0.05, 0.04],
     size: [0.07, 0.07, 0.08], confidence: 0.94, weight: 0.2, attributes: {healthy: true}}
  - {id: banana, class: banana, categories: [fruit, food, snack], color: yellow, position: [0.25, 0.18, 0.02],
     size: [0.06, 0.18, 0.04], confidence: 0.91, weight: 0.15, attributes: {healthy: true}}
  - {id: orange, class: orange, categories: [fruit, food, snack], color: orange, position: [0.55, 0.20, 0.04],
     size: [0.075, 0.075, 0.075], confidence: 0.92, weight: 0.2, attributes: {healthy: true}}
  - {id: cookie_box, class: box, aliases: [cookies], categories: [food, snack], color: brown,
     position: [0.60, 0.35, 0.04], size: [0.07, 0.12, 0.08], confidence: 0.9, weight: 0.3,
     attributes: {healthy: false, contents: cookies}}
  - {id: metal_bowl, class: bowl, categories: [container, dishware], color: grey,
     position: [0.65, 0.05, 0.03], size: [0.075, 0.075, 0.06], confidence: 0.93, weight: 0.3,
     attributes: {material: metal}}
  - {id: knife, class: knife, categories: [utensil, tool], color: grey, position: [0.28, -0.25, 0.01],
     size: [0.02, 0.2, 0.02], confidence: 0.9, weight: 0.1, attributes: {material: metal, sharp: true}}
  - {id: sponge, class: sponge, categories: [cleaning], color: yellow, position: [0.40, -0.40, 0.02],
     size: [0.06, 0.09, 0.04], confidence: 0.88, weight: 0.05}
  - {id: soda_can, class: can, aliases: [soda], categories: [drink], color: green,
     position: [0.70, -0.10, 0.06], size: [0.065, 0.065, 0.12], confidence: 0.92, weight: 0.35,
     attributes: {contents: soda, caffeinated: true}}
