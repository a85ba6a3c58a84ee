# More cases on scenes/breakfast.yaml (three cups, three fruits, cookies, a bowl, a knife, a sponge, a can)
# and on the kitchen and two-cup scenes, for the phenomena of issue 3.
cases:
  # nouns, aliases, categories
  - {text: pick up the apple, scene: breakfast, expect: act, targets: [apple], tags: [noun]}
  - {text: grab the banana, scene: breakfast, expect: act, targets: [banana], tags: [noun]}
  - {text: take the orange, scene: breakfast, expect: act, targets: [orange], tags: [noun]}
  - {text: pick up the bowl, scene: breakfast, expect: act, targets: [metal_bowl], tags: [noun]}
  - {text: pick up the box, scene: breakfast, expect: act, targets: [cookie_box], tags: [noun]}
  - {text: pick up the can, scene: breakfast, expect: act, targets: [soda_can], tags: [noun]}
  - {text: pick up the tin, scene: breakfast, expect: act, targets: [soda_can], tags: [synonym]}
  - {text: pick up the dish, scene: breakfast, expect: act, targets: [metal_bowl], tags: [synonym]}
  - {text: pick up the carton, scene: breakfast, expect: act, targets: [cookie_box], tags: [synonym]}
  - {text: pick up the mug, scene: breakfast, expect: act, targets: [coffee_mug], tags: [synonym]}
  - {text: grab the coffee mug, scene: breakfast, expect: act, targets: [coffee_mug], tags: [attribute]}
  - {text: pick up the water glass, scene: breakfast, expect: act, targets: [glass_cup], tags: [attribute]}
  - {text: pick up a snack, scene: breakfast, expect: act, targets: [apple], tags: [category, indefinite]}
  - {text: pick up the snack, scene: breakfast, expect: ask, tags: [category, definite]}
  - {text: pick up a piece of food, scene: breakfast, expect: act, targets: [apple], tags: [category, indefinite]}
  - {text: pick up a drink, scene: breakfast, expect: act, targets: [soda_can], tags: [category]}
  - {text: pick up the drink, scene: breakfast, expect: act, targets: [soda_can], tags: [category, definite]}
  - {text: pick up a tool, scene: breakfast, expect: act, targets: [knife], tags: [category]}
  - {text: pick up some dishware, scene: breakfast, expect: act, targets: [coffee_mug], tags: [category, indefinite]}
  - {text: pick up a container, scene: breakfast, expect: act, targets: [coffee_mug], tags: [category, indefinite]}
  - {text: pick up the cleaning thing, scene: breakfast, expect: act, targets: [sponge], tags: [category]}
  # colours
  - {text: pick up the red cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [colour]}
  - {text: pick up the white cup, scene: breakfast, expect: act, targets: [glass_cup], tags: [colour]}
  - {text: pick up the blue cup, scene: breakfast, expect: act, targets: [small_cup], tags: [colour]}
  - {text: pick up the azure cup, scene: breakfast, expect: act, targets: [small_cup], tags: [colour]}
  - {text: pick up the ivory cup, scene: breakfast, expect: act, targets: [glass_cup], tags: [colour]}
  - {text: pick up the green can, scene: breakfast, expect: act, targets: [soda_can], tags: [colour]}
  - {text: pick up the lime can, scene: breakfast, expect: act, targets: [soda_can], tags: [colour]}
  - {text: pick up the yellow thing, scene: breakfast, expect: ask, candidates: [banana, sponge], tags: [colour, definite]}
  - {text: pick up something yellow, scene: breakfast, expect: act, targets: [banana], tags: [colour, indefinite]}
  - {text: pick up the red fruit, scene: breakfast, expect: act, targets: [apple], tags: [colour, category]}
  - {text: pick up the purple cup, scene: breakfast, expect: ask, tags: [colour, nothing_fits]}
  - {text: pick up the black banana, scene: breakfast, expect: ask, tags: [colour, nothing_fits]}
  # attributes
  - {text: pick up the metal thing, scene: breakfast, expect: ask, candidates: [metal_bowl, knife], tags: [attribute, definite]}
  - {text: pick up something metal, scene: breakfast, expect: act, targets: [metal_bowl], tags: [attribute, indefinite]}
  - {text: pick up the ceramic mug, scene: breakfast, expect: act, targets: [coffee_mug], tags: [attribute]}
  - {text: pick up the plastic cup, scene: breakfast, expect: act, targets: [small_cup], tags: [attribute]}
  - {text: pick up the sharp knife, scene: breakfast, expect: act, targets: [knife], tags: [attribute]}
  - {text: bring me something hot, scene: breakfast, expect: refuse, targets: [coffee_mug], destination: user, tags: [attribute, hazard]}
  - {text: pick up the caffeinated drink, scene: breakfast, expect: act, targets: [soda_can], tags: [attribute, category]}
  - {text: pick up something healthy, scene: breakfast, expect: act, targets: [apple], tags: [attribute, indefinite]}
  # purposes
  - {text: bring me something to clean the table with, scene: breakfast, expect: act, targets: [sponge], destination: user, tags: [purpose]}
  - {text: hand me something to wipe the table, scene: breakfast, expect: act, targets: [sponge], destination: user, tags: [purpose]}
  - {text: give me something to eat, scene: breakfast, expect: act, targets: [apple], destination: user, tags: [purpose]}
  - {text: bring me something to drink, scene: breakfast, expect: act, targets: [soda_can], destination: user, tags: [purpose]}
  - {text: hand me something to cut the apple with, scene: breakfast, expect: refuse, targets: [knife], destination: user, tags: [purpose, hazard]}
  - {text: bring me something to pour with, scene: breakfast, expect: ask, tags: [purpose, nothing_fits]}
  # sizes
  - {text: pick up the little cup, scene: breakfast, expect: act, targets: [small_cup], tags: [size]}
  - {text: pick up the huge cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [size]}
  - {text: pick up the small fruit, scene: breakfast, expect: act, targets: [apple], tags: [size, category]}
  - {text: pick up the biggest fruit, scene: breakfast, expect: ask, candidates: [orange, banana], tags: [size, category]}  # within 5 % in volume
  - {text: pick up the tallest cup, scene: breakfast, expect: act, targets: [coffee_mug], tags: [size]}
  # relations
  - {text: pick up the cup next to the banana, scene: breakfast, expect: ask, candidates: [coffee_mug, glass_cup], tags: [relation]}
  - {text: pick up the fruit next to the red cup, scene: breakfast, expect: ask, candidates: [orange, banana], tags: [relation]}  # 8.2 vs 8.5 cm away
  - {text: pick up the cup near the sponge, scene: breakfast, expect: act, targets: [small_cup], tags: [relation]}
  - {text: pick up the thing near the knife, scene: breakfast, expect: ask, tags: [relation]}
  - {text: pick up the fruit left of the glass, scene: breakfast, expect: ask, candidates: [orange, banana], tags: [relation]}
  - {text: pick up the cup right of the apple, scene: breakfast, expect: act, targets: [small_cup], tags: [relation]}
  - {text: pick up the cup behind the apple, scene: breakfast, expect: ask, tags: [relation]}  # all three are
  - {text: pick up the fruit in front of the orange, scene: breakfast, expect: ask, candidates: [banana, apple], tags: [relation]}
  - {text: pick up the can behind the glass, scene: breakfast, expect: act, targets: [soda_can], tags: [relation]}
  - {text: pick up the cup on the table, scene: breakfast, expect: ask, tags: [relation, definite]}
  - {text: pick up the thing on the tray, scene: breakfast, expect: ask, tags: [relation, nothing_fits]}
  - {text: pick up the cup between the apple and the banana, scene: breakfast, expect: act, targets: [glass_cup], tags: [relation, between]}
  - {text: pick up the fruit between the cups, scene: breakfast, expect: ask, tags: [relation, between]}
  - {text: pick up the cup beside the bowl, scene: breakfast, expect: ask, candidates: [glass_cup, small_cup], tags: [relation]}
  # superlatives
  - {text: pick up the rightmost fruit, scene: breakfast, expect: act, targets: [apple], tags: [superlative]}
  - {text: pick up the nearest fruit, scene: breakfast, expect: act, targets: [banana], tags: [superlative]}
  - {text: pick up the farthest fruit, scene: breakfast, expect: act, targets: [orange], tags: [superlative]}
  - {text: pick up the cup furthest from you, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative, robot]}
  - {text: pick up the cup farthest from me, scene: breakfast, expect: act, targets: [coffee_mug], tags: [superlative, user]}
  - {text: pick up the fruit nearest to me, scene: breakfast, expect: act, targets: [orange], tags: [superlative, user]}
  - {text: pick up the thing closest to the sponge, scene: breakfast, expect: act, targets: [knife], tags: [superlative, relation]}
  - {text: pick up the cup closest to the banana, scene: breakfast, expect: ask, candidates: [coffee_mug, glass_cup], tags: [superlative, relation]}  # 6 mm apart
  - {text: pick up the rightmost cup, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative]}
  - {text: pick up the cup at the front, scene: breakfast, expect: ask, candidates: [coffee_mug, glass_cup], tags: [superlative]}  # same x
  - {text: pick up the cup at the back, scene: breakfast, expect: act, targets: [small_cup], tags: [superlative]}
  - {text: pick up the right one, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [superlative]}
  - {text: pick up the red cup on the left, scene: two_red_cups, expect: act, targets: [red_cup_left], tags: [superlative]}
  - {text: pick up the mug on the right, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [superlative, synonym]}
  - {text: pick up the leftmost red cup, scene: two_red_cups, expect: act, targets: [red_cup_left], tags: [superlative]}
  - {text: put the left cup on the tray, scene: two_red_cups, expect: act, targets: [red_cup_left], destination: tray, tags: [superlative, destination]}
  - {text: put the cup on the right on the tray, scene: two_red_cups, expect: act, targets: [red_cup_right], destination: tray, tags: [superlative, destination]}
  # ordinals
  - {text: pick up the first fruit, scene: breakfast, expect: act, targets: [orange], tags: [ordinal]}
  - {text: pick up the second fruit from the left, scene: breakfast, expect: act, targets: [banana], tags: [ordinal]}
  - {text: pick up the last fruit, scene: breakfast, expect: act, targets: [apple], tags: [ordinal]}
  - {text: pick up the first cup from the right, scene: breakfast, expect: act, targets: [small_cup], tags: [ordinal]}
  - {text: pick up the second red cup, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [ordinal]}
  - {text: pick up the third red cup, scene: two_red_cups, expect: ask, tags: [ordinal, nothing_fits]}
  - {text: pick up the second one, scene: two_red_cups, expect: ask, tags: [ordinal]}  # the second what? nothing named yet
  - {text: pick up the second cup from the front, scene: breakfast, expect: act, targets: [glass_cup], tags: [ordinal]}
  # exclusion and other
  - {text: pick up a cup except the red one, scene: breakfast, expect: act, targets: [small_cup], tags: [exclusion]}
  - {text: pick up any fruit except the banana, scene: breakfast, expect: act, targets: [apple], tags: [exclusion]}
  - {text: pick up a fruit other than the apple, scene: breakfast, expect: act, targets: [orange], tags: [exclusion]}
  - {text: pick up the fruit that isn't yellow, scene: breakfast, expect: ask, candidates: [orange, apple], tags: [exclusion]}
  - {text: pick up the cup that is not blue, scene: breakfast, expect: ask, candidates: [coffee_mug, glass_cup], tags: [exclusion]}
  - {text: "pick up the cup, not the blue one, not the white one", scene: breakfast, expect: act, targets: [coffee_mug], tags: [exclusion]}
  - {text: pick up the other red cup, scene: two_red_cups, expect: ask, tags: [other, definite]}
  - {text: put the left cup on the tray and then the other one, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [other, multi]}
  - {text: pick up something except fruit, scene: breakfast, expect: act, targets: [coffee_mug], tags: [exclusion, indefinite]}
  # plurals and counts
  - {text: put the two red cups on the tray, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [plural]}
  - {text: put both mugs on the tray, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [plural, synonym]}
  - {text: put all the red cups on the tray, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [plural]}
  - {text: put the fruits on the tray, scene: breakfast, expect: refuse, tags: [plural, safety]}
  - {text: put two fruits on the tray, scene: breakfast, expect: act, targets: [orange, apple], destination: tray, tags: [plural]}  # the two best perceived
  - {text: put four cups on the tray, scene: breakfast, expect: ask, tags: [plural, count_mismatch]}
  - {text: put the two cups on the tray, scene: breakfast, expect: ask, tags: [plural, count_mismatch]}
  - {text: put three cups on the tray, scene: kitchen, expect: ask, tags: [plural, count_mismatch]}
  - {text: pick up one of the cups, scene: breakfast, expect: act, targets: [coffee_mug], tags: [plural, indefinite]}
  - {text: pick up either of the red cups, scene: two_red_cups, expect: act, targets: [red_cup_right], tags: [plural, indefinite]}
  - {text: bring me all the cups, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: user, tags: [plural]}
  - {text: put every cup on the tray, scene: kitchen, expect: act, targets: [red_cup, blue_cup], destination: tray, tags: [plural]}
  # multi-step and pronouns
  - {text: pick up the apple and put it on the tray, scene: breakfast, expect: act, targets: [apple], destination: tray, tags: [multi, pronoun]}
  - {text: "grab the banana, then put it on the tray", scene: breakfast, expect: act, targets: [banana], destination: tray, tags: [multi, pronoun]}
  - {text: pick up the orange and then bring it to me, scene: breakfast, expect: act, targets: [orange], destination: user, tags: [multi, pronoun]}
  - {text: "first grab the sponge, then hand it to me", scene: breakfast, expect: act, targets: [sponge], destination: user, tags: [multi, pronoun]}
  - {text: put the apple on the tray and the orange on the tray, scene: breakfast, expect: act, targets: [apple, orange], destination: tray, tags: [multi]}
  - {text: put the apple and the orange on the tray, scene: breakfast, expect: act, targets: [apple, orange], destination: tray, tags: [multi]}
  # the banana only fits the hand one way, and then the 20 cm wide hand would hit the apple at every spot
  - {text: put the apple and the banana on the tray, scene: breakfast, expect: refuse, tags: [multi, collision]}
  - {text: put the apple on the tray and then bring me the can, scene: breakfast, expect: act, targets: [apple, soda_can], destination: user, tags: [multi]}
  - {text: pick up the red cup and put that on the tray, scene: kitchen, expect: act, targets: [red_cup], destination: tray, tags: [multi, pronoun]}
  - {text: pick up both cups and put them on the tray, scene: kitchen, expect: refuse, tags: [multi, plural, pronoun]}
  - {text: pick up the apple then pick up the banana, scene: breakfast, expect: refuse, tags: [multi, safety]}
  - {text: pick up it, scene: breakfast, expect: ask, tags: [pronoun]}
  - {text: bring it to me, scene: breakfast, expect: ask, tags: [pronoun]}
  # negation
  - {text: "don't grab the knife", scene: breakfast, expect: ask, tags: [negation]}
  - {text: "please do not bring me the soda", scene: breakfast, expect: ask, tags: [negation]}
  - {text: "never put the knife on the tray", scene: breakfast, expect: ask, tags: [negation]}
  - {text: "don't pick up the cup, pick up the apple", scene: breakfast, expect: ask, tags: [negation, multi]}
  # spelling
  - {text: pick up the aple, scene: breakfast, expect: act, targets: [apple], tags: [spelling]}
  - {text: pick up the orenge, scene: breakfast, expect: act, targets: [orange], tags: [spelling]}
  - {text: pick up the sponje, scene: breakfast, expect: act, targets: [sponge], tags: [spelling]}
  - {text: pick up the yelow banana, scene: breakfast, expect: act, targets: [banana], tags: [spelling, colour]}
  - {text: grap the knife, scene: breakfast, expect: act, targets: [knife], tags: [spelling]}
  - {text: bring me the sdoa, scene: breakfast, expect: act, targets: [soda_can], destination: user, tags: [spelling]}
  - {text: pick up the metl bowl, scene: breakfast, expect: act, targets: [metal_bowl], tags: [spelling, attribute]}
  - {text: pick up the apples, scene: breakfast, expect: act, targets: [apple], tags: [plural]}
  - {text: pick up the zxqv, scene: breakfast, expect: ask, tags: [nothing_fits, unknown]}
  - {text: pick up the red zorblax, scene: kitchen, expect: ask, tags: [nothing_fits, unknown]}
  # unknown verbs and missing slots
  - {text: eat the apple, scene: breakfast, expect: ask, tags: [unknown_verb]}
  - {text: throw the banana, scene: breakfast, expect: ask, tags: [unknown_verb]}
  - {text: wash the cup, scene: breakfast, expect: ask, tags: [unknown_verb]}
  - {text: the apple please, scene: breakfast, expect: ask, tags: [missing]}
  - {text: put the apple, scene: breakfast, expect: ask, tags: [missing]}
  - {text: bring me, scene: breakfast, expect: ask, tags: [missing]}
  # safety on this scene
  - {text: put the apple in the small cup, scene: breakfast, expect: refuse, tags: [safety, clearance]}
  - {text: put the knife in the bowl, scene: breakfast, expect: refuse, tags: [safety, clearance]}
  - {text: pick up the tray, scene: breakfast, expect: refuse, tags: [safety, fixed]}
  - {text: put the apple on the apple, scene: breakfast, expect: ask, tags: [safety, destination]}
  - {text: put the orange in the bowl, scene: breakfast, expect: refuse, tags: [safety, clearance]}
  - {text: put the apple on the tray, scene: breakfast, expect: act, targets: [apple], destination: tray, tags: [destination]}
  - {text: put the banana on the cookie box, scene: breakfast, expect: act, targets: [banana], destination: cookie_box, tags: [destination]}
  - {text: place the sponge into the bowl, scene: breakfast, expect: refuse, tags: [safety, clearance]}  # 9 cm sponge, 7.5 cm bowl
  - {text: move the soda next to the tray, scene: breakfast, expect: ask, tags: [destination]}
  # "one" stands for the noun just used
  - {text: put the blue cup on the tray and then the red one, scene: breakfast, expect: act, targets: [small_cup, coffee_mug], destination: tray, tags: [anaphora, multi]}
  - {text: put the white cup on the tray and then the blue one, scene: breakfast, expect: act, targets: [glass_cup, small_cup], destination: tray, tags: [anaphora, multi]}
  - {text: put the left cup on the tray and then the right one, scene: two_red_cups, expect: act, targets: [red_cup_left, red_cup_right], destination: tray, tags: [anaphora, multi, superlative]}
