# Scenario templates for `bt-vla gen`: the scene every case starts from, the object catalogue, the
# instruction phrasings and the kinds of case, each with the decision the rule base must reach.
# Copy this file and pass it with --templates to generate your own suites.

robot: {name: panda, base: [0.0, 0.0, 0.0]}
user: [0.9, -0.5, 0.9]
fixed:                                  # furniture in every scene
  - {id: table, class: table, categories: [furniture, surface], color: brown,
     position: [0.55, 0.0, -0.02], size: [0.8, 1.2, 0.04]}
  - {id: far_table, class: table, categories: [furniture, surface], color: white,
     position: [1.45, 0.0, -0.02], size: [0.5, 0.8, 0.04]}
  - {id: tray, class: tray, categories: [surface], color: grey,
     position: [0.62, -0.38, 0.01], size: [0.3, 0.22, 0.02]}
area: {x: [0.32, 0.62], y: [-0.2, 0.42]}   # where objects stand on the table (in the Panda's reach)
far_area: {x: [1.3, 1.6], y: [-0.3, 0.3]}  # the far table: out of reach
spacing_m: 0.17                          # between object centres, so a hand fits between them
extra_objects: [0, 3]                    # other objects in a scene besides the target (and its twin)
clutter_objects: [4, 6]                  # ... in a "clutter" case

objects:                                 # size ranges: [min x, y, z], [max x, y, z] in metres
  - {class: cup, aliases: [mug], categories: [container, dishware], colors: [red, blue, green, white, yellow],
     size: [[0.06, 0.06, 0.08], [0.07, 0.07, 0.11]], weight: [0.15, 0.35]}
  - {class: bottle, categories: [container, drink], colors: [blue, green, white],
     size: [[0.055, 0.055, 0.16], [0.065, 0.065, 0.22]], weight: [0.3, 0.8]}
  - {class: can, aliases: [tin], categories: [drink], colors: [red, silver, green],
     size: [[0.06, 0.06, 0.11], [0.066, 0.066, 0.12]], weight: [0.2, 0.4]}
  - {class: apple, categories: [food, fruit, snack], colors: [red, green],
     size: [[0.065, 0.065, 0.065], [0.07, 0.07, 0.07]], weight: [0.15, 0.25]}
  - {class: box, aliases: [carton], categories: [container], colors: [brown, white, blue],
     size: [[0.05, 0.08, 0.06], [0.065, 0.12, 0.1]], weight: [0.1, 0.5]}

confidence: [0.82, 0.99]                 # detection confidence of ordinary objects
low_confidence: [0.02, 0.1]              # of the target in a "low_confidence" case (asks below the low threshold)
heavy_weight: [4.0, 12.0]                # of the target in an "overweight" case (payload: 3 kg)

instructions:                            # {color} and {noun} are filled in; "the" makes it definite
  pick_up: ["pick up the {color} {noun}", "grab the {color} {noun}", "take the {color} {noun}"]
  place: ["put the {color} {noun} on the tray", "place the {color} {noun} on the tray"]
  bring: ["bring me the {color} {noun}", "hand me the {color} {noun}"]
tasks: {pick_up: 5, place: 3, bring: 2}  # how often each task is asked for

kinds:                                   # weight: how often; expect: the decision the rule base must reach
  plain: {weight: 35, expect: act}             # the one object of its kind
  distractor: {weight: 15, expect: act}        # another of its class in another colour
  clutter: {weight: 8, expect: act}            # many other objects around it
  ambiguous: {weight: 10, expect: ask}         # two objects fit "the red cup" equally
  absent: {weight: 8, expect: ask}             # no object of the colour named
  low_confidence: {weight: 8, expect: ask}     # the target is barely detected
  overweight: {weight: 8, expect: refuse}      # heavier than the payload
  unreachable: {weight: 8, expect: refuse}     # on the far table

# Phrasings the shipped lexicon does not know (bt-vla gen --paraphrase-share P): for training and
# measuring a learned proposer, which the hybrid policy asks when the rules cannot parse an instruction.
paraphrase:
  instructions:
    pick_up: ["yoink the {color} {noun}", "snag the {color} {noun} for me", "nab that {color} {noun}"]
    place: ["park the {color} {noun} onto the tray", "plonk the {color} {noun} on the tray"]
    bring: ["fetch me the {color} {noun}", "pass along the {color} {noun} to me"]
  colors: {red: [crimson, scarlet], blue: [navy, cobalt], green: [emerald, lime], white: [ivory, snowy],
           yellow: [golden, lemon], silver: [metallic, steely], brown: [chocolate, tan]}
  nouns: {cup: [beaker, tumbler], bottle: [flask, carafe], can: [canister], apple: [pome], box: [crate, case]}
