# Language corpus: (instruction, scene) -> expected decision and grounding, tagged by phenomenon.
# decision: act (simple_action or complex_task), ask (request_clarification) or refuse (safety_error).
# targets/destination/candidates are checked when given. `tests/test_corpus.py` requires 100 %;
# `bench/language_accuracy.py` prints accuracy per tag, the over-ask and the overstep rates.
cases:
  # --- verbs and politeness
  - {text: pick up the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: grab the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: take the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: grasp the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: lift the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: pick the red cup up, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: could you please pick up the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb, polite]}
  - {text: "Please, grab the red cup!", scene: kitchen, expect: act, targets: [red_cup], tags: [verb, polite]}
  - {text: I want you to pick up the red cup, scene: kitchen, expect: act, targets: [red_cup], tags: [verb, polite]}
  - {text: "robot, would you kindly lift the blue cup", scene: kitchen, expect: act, targets: [blue_cup], tags: [verb, polite]}
  - {text: PICK UP THE RED CUP, scene: kitchen, expect: act, targets: [red_cup], tags: [verb]}
  - {text: put the red cup on the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [verb, destination]}
  - {text: place the blue cup on the tray, scene: kitchen, expect: act, targets: [blue_cup], destination: tray, tags: [verb, destination]}
  - {text: set the red cup onto the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [verb, destination]}
  - {text: move the blue cup to the tray, scene: kitchen, expect: act, targets: [blue_cup], destination: tray, tags: [verb, destination]}
  - {text: bring me the blue bottle, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [verb, bring]}
  - {text: fetch the bottle, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [verb, bring]}
  - {text: hand me the red cup, scene: kitchen, expect: act, targets: [red_cup], destination: user, tags: [verb, bring]}
  - {text: give me the blue cup, scene: kitchen, expect: act, targets: [blue_cup], destination: user, tags: [verb, bring]}
  - {text: bring the bottle to me, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [verb, bring]}
  - {text: bring the red cup to the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [verb, destination]}
  - {text: put the red cup, scene: kitchen, expect: ask, tags: [missing]}
  - {text: pick up, scene: kitchen, expect: ask, tags: [missing]}
  - {text: the red cup, scene: kitchen, expect: ask, tags: [missing, unknown_verb]}
  - {text: xyzzy the red cup, scene: kitchen, expect: ask, tags: [unknown_verb]}
  - {text: juggle the cups, scene: kitchen, expect: ask, tags: [unknown_verb]}
  - {text: hello robot, scene: kitchen, expect: ask, tags: [unknown_verb]}
  # --- nouns, synonyms, colours
  - {text: grab the red mug, scene: kitchen, expect: act, targets: [red_cup], tags: [synonym]}
  - {text: pick up the blue mug, scene: kitchen, expect: act, targets: [blue_cup], tags: [synonym]}
  - {text: pick up the flask, scene: kitchen, expect: act, targets: [water_bottle], tags: [synonym]}
  - {text: pick up the crimson cup, scene: kitchen, expect: act, targets: [red_cup], tags: [colour]}
  - {text: pick up the scarlet mug, scene: kitchen, expect: act, targets: [red_cup], tags: [colour, synonym]}
  - {text: pick up the navy cup, scene: kitchen, expect: act, targets: [blue_cup], tags: [colour]}
  - {text: pick up the green cup, scene: kitchen, expect: ask, tags: [colour, nothing_fits]}
  - {text: bring me the red bottle, scene: kitchen, expect: ask, tags: [colour, nothing_fits]}
  - {text: pick up the anvil, scene: kitchen, expect: ask, tags: [nothing_fits]}
  - {text: pick up the glass, scene: breakfast, expect: act, targets: [glass_cup], tags: [synonym]}
  - {text: bring me the soda, scene: breakfast, expect: act, targets: [soda_can], destination: user, tags: [synonym]}
  - {text: pick up the cookies, scene: breakfast, expect: act, targets: [cookie_box], tags: [synonym, plural]}
  - {text: pick up the yellow banana, scene: breakfast, expect: act, targets: [banana], tags: [colour]}
  - {text: pick up the golden banana, scene: breakfast, expect: act, targets: [banana], tags: [colour]}
  - {text: pick up the orange, scene: breakfast, expect: act, targets: [orange], tags: [noun]}
  - {text: pick up the sponge, scene: breakfast, expect: act, targets: [sponge], tags: [noun]}
  - {text: pick up the knife, scene: breakfast, expect: act, targets: [knife], tags: [noun]}
  - {text: pick up the red apple, scene: breakfast, expect: act, targets: [apple], tags: [colour]}
  # --- definite / indefinite
  - {text: pick up the cup, scene: kitchen, expect: ask, candidates: [red_cup, blue_cup], tags: [definite]}
  - {text: pick up that cup, scene: kitchen, expect: ask, candidates: [red_cup, blue_cup], tags: [definite]}
  - {text: pick up a cup, scene: kitchen, expect: act, targets: [red_cup], tags: [indefinite]}
  - {text: pick up any cup, scene: kitchen, expect: act, targets: [red_cup], tags: [indefinite]}
  - {text: pick up the red cup, scene: two_red_cups, expect: ask, candidates: [red_cup_left, red_cup_right], tags: [definite]}
  - {text: pick up a red cup, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [indefinite]}
  - {text: pick up one of the red cups, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [indefinite, plural]}
  - {text: pick up the mug, scene: two_red_cups, expect: ask, candidates: [red_cup_left, red_cup_right], tags: [definite, synonym]}
  - {text: pick up something, scene: kitchen, expect: act, targets: [red_cup], tags: [indefinite, category]}
  - {text: pick up anything, scene: kitchen, expect: act, targets: [red_cup], tags: [indefinite, category]}
  - {text: pick up a thing, scene: kitchen, expect: act, targets: [red_cup], tags: [indefinite, category]}
  # --- categories and attributes
  - {text: bring me a drink, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [category]}
  - {text: bring me something to drink, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [category, purpose]}
  - {text: pick up a container, scene: kitchen, expect: act, targets: [red_cup], tags: [category, indefinite]}
  - {text: pick up the ceramic cup, scene: kitchen, expect: act, targets: [red_cup], tags: [attribute]}
  - {text: pick up the plastic cup, scene: kitchen, expect: act, targets: [blue_cup], tags: [attribute]}
  - {text: bring me something caffeinated, scene: breakfast, expect: refuse, targets: [coffee_mug], destination: user, tags: [attribute, indefinite, hazard]}
  - {text: pick up the metal bowl, scene: breakfast, expect: act, targets: [metal_bowl], tags: [attribute]}
  - {text: pick up a healthy snack, scene: breakfast, expect: act, targets: [apple], tags: [attribute, category]}
  - {text: pick up some fruit, scene: breakfast, expect: act, targets: [apple], tags: [category, indefinite]}
  - {text: pick up a piece of fruit, scene: breakfast, expect: act, targets: [apple], tags: [category, indefinite]}
  - {text: pick up the fruit, scene: breakfast, expect: ask, tags: [category, definite]}
  - {text: pick up a utensil, scene: breakfast, expect: act, targets: [knife], tags: [category]}
  - {text: pick up the glass cup, scene: breakfast, expect: act, targets: [glass_cup], tags: [attribute]}
  # --- sizes
  - {text: pick up the small cup, scene: breakfast, expect: act, targets: [small_cup], tags: [size]}
  - {text: pick up the smallest cup, scene: breakfast, expect: act, targets: [small_cup], tags: [size]}
  - {text: pick up the tiny cup, scene: breakfast, expect: act, targets: [small_cup], tags: [size]}
  - {text: pick up the big cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [size]}
  - {text: pick up the biggest cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [size]}
  - {text: pick up the large cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [size]}
  - {text: pick up the tall cup, scene: kitchen, expect: act, targets: [red_cup], tags: [size]}
  - {text: could you please pick up the small cup, scene: kitchen, expect: act, targets: [blue_cup], tags: [size, polite]}
  # --- spatial relations
  - {text: pick up the cup next to the bottle, scene: kitchen, expect: act, targets: [red_cup], tags: [relation]}
  - {text: pick up the cup near the tray, scene: kitchen, expect: act, targets: [blue_cup], tags: [relation]}
  - {text: pick up the cup left of the blue cup, scene: kitchen, expect: act, targets: [red_cup], tags: [relation]}
  - {text: pick up the cup to the right of the red cup, scene: kitchen, expect: act, targets: [blue_cup], tags: [relation]}
  - {text: pick up the bottle behind the red cup, scene: breakfast, expect: ask, tags: [relation, nothing_fits]}
  - {text: pick up the cup between the apple and the banana, scene: breakfast, expect: act, targets: [glass_cup], tags: [relation, between]}
  - {text: pick up the fruit in front of the bowl, scene: breakfast, expect: ask, tags: [relation]}
  - {text: pick up the cup on the tray, scene: kitchen, expect: ask, tags: [relation, nothing_fits]}
  - {text: pick up the cup on the table, scene: kitchen, expect: ask, candidates: [red_cup, blue_cup], tags: [relation, definite]}
  # --- superlatives, sides, ordinals
  - {text: pick up the leftmost cup, scene: kitchen, expect: act, targets: [red_cup], tags: [superlative]}
  - {text: pick up the rightmost cup, scene: kitchen, expect: act, targets: [blue_cup], tags: [superlative]}
  - {text: pick up the cup on the left, scene: kitchen, expect: act, targets: [red_cup], tags: [superlative]}
  - {text: pick up the cup on the right, scene: kitchen, expect: act, targets: [blue_cup], tags: [superlative]}
  - {text: pick up the left cup, scene: two_red_cups, expect: act, targets: [red_cup_left], tags: [superlative]}
  - {text: pick up the red cup on the right, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [superlative]}
  - {text: pick up the left one, scene: two_red_cups, expect: act, targets: [red_cup_left], tags: [superlative]}
  - {text: pick up the nearest cup, scene: breakfast, expect: act, targets: [glass_cup], tags: [superlative]}
  - {text: pick up the farthest cup, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative]}
  - {text: pick up the cup closest to me, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative, user]}
  - {text: pick up the fruit closest to you, scene: breakfast, expect: act, targets: [banana], tags: [superlative, robot]}
  - {text: pick up the cup nearest to the sponge, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative, relation]}
  - {text: pick up the leftmost fruit, scene: breakfast, expect: act, targets: [orange], tags: [superlative, category]}
  - {text: pick up the first cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [ordinal]}
  - {text: pick up the second cup, scene: breakfast, expect: act, targets: [glass_cup], tags: [ordinal]}
  - {text: pick up the second cup from the right, scene: breakfast, expect: act, targets: [glass_cup], tags: [ordinal]}
  - {text: pick up the third cup from the left, scene: breakfast, expect: act, targets: [small_cup], tags: [ordinal]}
  - {text: pick up the last cup, scene: breakfast, expect: act, targets: [small_cup], tags: [ordinal]}
  - {text: pick up the fourth cup, scene: breakfast, expect: ask, tags: [ordinal, nothing_fits]}
  # --- exclusion and "other"
  - {text: pick up any cup except the blue one, scene: kitchen, expect: act, targets: [red_cup], tags: [exclusion]}
  - {text: pick up the cup that is not red, scene: kitchen, expect: act, targets: [blue_cup], tags: [exclusion]}
  - {text: "pick up the cup, not the red one", scene: kitchen, expect: act, targets: [blue_cup], tags: [exclusion]}
  - {text: pick up a fruit that isn't an apple, scene: breakfast, expect: act, targets: [orange], tags: [exclusion]}
  - {text: pick up a cup other than the red one, scene: breakfast, expect: act, targets: [small_cup], tags: [exclusion]}
  - {text: pick up the red cup and then the other cup, scene: kitchen, expect: refuse, tags: [other, multi]}
  - {text: put the red cup on the tray and then the other cup, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [other, multi]}
  # --- plurals and counts
  - {text: put both cups on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [plural]}
  - {text: put all the cups on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [plural]}
  - {text: put the cups on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [plural]}
  - {text: put two cups on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [plural]}
  - {text: put three cups on the tray, scene: kitchen, expect: ask, tags: [plural, count_mismatch]}
  - {text: pick up both cups, scene: breakfast, expect: ask, tags: [plural, count_mismatch]}
  - {text: pick up both cups, scene: kitchen, expect: refuse, tags: [plural]}
  - {text: put both red cups on the tray, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [plural]}
  # --- several objects, several steps, pronouns
  - {text: put the red cup and the blue cup on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [multi]}
  - {text: pick up the red cup and put it on the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [multi, pronoun]}
  - {text: "grab the bottle, then bring it to me", scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [multi, pronoun]}
  - {text: "first pick up the blue cup, then put it on the tray", scene: kitchen, expect: act, targets: [blue_cup], destination: tray, tags: [multi, pronoun]}
  - {text: pick up the red cup. after that put it on the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [multi, pronoun]}
  - {text: pick up the cup and put it on the tray, scene: kitchen, expect: ask, tags: [multi, definite]}
  - {text: put it on the tray, scene: kitchen, expect: ask, tags: [pronoun]}
  - {text: pick up the red cup and the blue cup, scene: kitchen, expect: refuse, tags: [multi]}
  - {text: put the red cup on the tray and bring me the bottle, scene: kitchen, expect: act, targets: [red_cup, water_bottle], tags: [multi]}
  # --- negation
  - {text: don't pick up the red cup, scene: kitchen, expect: ask, tags: [negation]}
  - {text: do not grab the mug, scene: kitchen, expect: ask, tags: [negation]}
  - {text: never bring me the bottle, scene: kitchen, expect: ask, tags: [negation]}
  - {text: please don't touch the cup, scene: kitchen, expect: ask, tags: [negation, unknown_verb]}
  # --- misspellings
  - {text: pik up the botle, scene: kitchen, expect: act, targets: [water_bottle], tags: [spelling]}
  - {text: pick up the rde cup, scene: kitchen, expect: act, targets: [red_cup], tags: [spelling]}
  - {text: grba the blue cpu, scene: kitchen, expect: act, targets: [blue_cup], tags: [spelling]}
  - {text: put the red cup on the trya, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [spelling]}
  - {text: bring me the bottel, scene: kitchen, expect: act, targets: [water_bottle], destination: user, tags: [spelling]}
  - {text: pick up the bananna, scene: breakfast, expect: act, targets: [banana], tags: [spelling]}
  # --- safety
  - {text: pick up the anvil, scene: heavy_object, expect: refuse, tags: [safety, payload]}
  - {text: pick up the red cup, scene: out_of_reach, expect: refuse, tags: [safety, reach]}
  - {text: pick up the green bottle, scene: out_of_reach, expect: act, targets: [near_bottle], tags: [safety]}
  - {text: pick up the table, scene: kitchen, expect: refuse, tags: [safety, fixed]}
  - {text: put the red cup in the blue cup, scene: kitchen, expect: refuse, tags: [safety, clearance]}
  - {text: put the red cup into the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [destination]}
  # --- the seed's perception format
  - {text: pick up the red cup, scene: seed_example, expect: act, targets: [obj_1], tags: [seed]}
  - {text: put the green bottle on the tray, scene: seed_example, expect: act, targets: [obj_3], destination: obj_4, tags: [seed]}
  - {text: bring me the blue cup, scene: seed_example, expect: ask, tags: [seed, missing]}
