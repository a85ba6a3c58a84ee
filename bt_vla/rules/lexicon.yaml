# The words bt_vla understands. Every list is matched case-insensitively; multi-word phrases are
# matched before single words ("pick up" before "pick"). A --rules DIR lexicon.yaml is merged over this
# one: new keys extend, same keys replace.

# task -> the phrases that name it. The task names are looked up in tasks.yaml.
verbs:
  pick_up: [pick up, pick, grab, take, grasp, lift, get, collect, seize]
  place: [put, place, set, put down, set down, lay, drop off, stand]
  bring: [bring, fetch, hand, give, pass, deliver, get me, hand me, give me, pass me, bring me]
  move: [move, shift, transfer, relocate, carry]

# particles that may trail the object: "pick the cup up", "put the cup down"
particles: [up, down]

# noun -> synonyms. Scene classes, aliases and categories are nouns too, without being listed here.
nouns:
  cup: [mug, teacup, beaker]
  bottle: [flask, jar]
  tray: [platter, serving tray]
  bowl: [dish]
  plate: [saucer]
  can: [tin, soda can]
  box: [carton, package]
  table: [desk, counter, worktop]
  block: [cube, brick]
  ball: [sphere]
  apple: []
  banana: []
  book: []
  sponge: []
  knife: []
  anvil: []
  object: [thing, item, something, anything, one]

# classes that are furniture, surfaces or receptacles: `fixed` defaults to true for them when a
# scene object does not say
fixed_classes: [table, counter, shelf, tray, sink, microwave, cabinet, bin, floor, desk]

# colour -> the words that name it
colors:
  red: [red, crimson, scarlet, maroon]
  blue: [blue, navy, azure, cyan]
  green: [green, lime, olive]
  yellow: [yellow, golden]
  white: [white, ivory]
  black: [black, dark]
  orange: [orange]
  purple: [purple, violet]
  pink: [pink]
  brown: [brown]
  grey: [grey, gray, silver]

# size words, compared with the other objects of the same class: "smallest" end or "largest" end
sizes:
  small: {words: [small, little, tiny, short, smaller, smallest, mini], end: smallest}
  large: {words: [large, big, tall, huge, larger, bigger, biggest, largest, taller, tallest], end: largest}

# spatial prepositions. For tasks that take a destination, the first of these starts the destination;
# for the others it starts a relation on the target ("the cup on the tray").
prepositions:
  "on": ["on", onto, on top of, upon, over]
  in: [in, into, inside, within]
  to: [to, towards, toward]
  near: [near, next to, beside, by, close to]
  under: [under, beneath, below, underneath]
  between: [between]
  closest_to: [closest to, nearest to]
  farthest_from: [farthest from, furthest from]
  left_of: [left of, to the left of, on the left of]
  right_of: [right of, to the right of, on the right of]
  in_front_of: [in front of]
  behind: [behind, in back of]

articles:
  definite: [the, that, this, those, these, my, your, both]
  indefinite: [a, an, some, any, another]
  # nouns that are indefinite by themselves: "pick up something" takes any fitting object
  indefinite_nouns: [something, anything]

# words before the verb that forbid the action: "don't pick up the cup" is never acted on
negations: ["don't", dont, do not, never, not, "doesn't", "cannot", "can't", "no"]

# words that carry no meaning for the task (politeness, fillers)
# ("to" before the verb, as in "I want you to pick up ...", is dropped too)
fillers: [please, could, would, can, will, you, kindly, robot, just, now, go, ahead, ok, okay, hey, for,
          i, want, need, like, thanks, thank, "yes", also, carefully, gently, quickly, of, course, first, finally,
          too, as well, again]

# words that mean the person (the scene's `user` point)
user_words: [me, us, myself, user, here]

# pronouns that refer back to the previous target inside one instruction
pronouns: [it, that, them, this one, that one]

# words that join two steps into a multi-step instruction
conjunctions: [and then, after that, then, and, afterwards, next]

# "both cups", "two cups", "all the cups": how many objects the step is about
quantities:
  all: [all, every, each]
  "1": [one of, any of, either of, any one of, a piece of, piece of, a bit of]
  "2": [two, both, pair of, a couple of, couple of, a pair of]
  "3": [three]
  "4": [four]
  "5": [five]

# which one of the fitting objects, by position from the robot's point of view
superlatives:
  # the person faces the robot, so their left is the robot's right ("on my left" = rightmost)
  leftmost: [leftmost, left, on the left, at left, at the left, to the left, left-hand, left hand, on my right,
             to my right, my right, on your left, to your left, your left]
  rightmost: [rightmost, right, on the right, at right, at the right, to the right, right-hand, right hand,
              on my left, to my left, my left, on your right, to your right, your right]
  frontmost: [frontmost, front, in front, at the front]
  backmost: [backmost, back, at the back, in the back, rear]
  nearest: [nearest, closest, closer, nearer]
  farthest: [farthest, furthest, farther, further]

# "the second cup (from the left)"; the default side is the left
ordinals:
  "1": [first]
  "2": [second]
  "3": [third]
  "4": [fourth]
  "-1": [last]
ordinal_sides:
  left: [from the left, from left]
  right: [from the right, from right]
  front: [from the front]
  back: [from the back]

# "the other cup": not the object just used
others: [other]

# "any cup except the blue one", "a fruit that isn't an apple", "not the red one"
exclusions: [except, except for, but, but not, other than, apart from, not, "that isn't", that isnt, that is not,
             "which isn't", which isnt, which is not, "that's not", "that aren't", that are not]

# words that mean the robot itself ("the cup closest to you")
robot_words: [you, yourself]

# in a conversation: drop the robot's open question
cancel_words: [never mind, nevermind, cancel, forget it, forget about it, nothing, stop asking]

# purpose phrases: "something to clean the table with" -> the classes or categories that serve the
# purpose, the preferred first
purposes:
  drink: [drink, bottle, can, cup]
  clean: [cleaning, sponge, cloth, towel]
  wipe: [cleaning, sponge, cloth, towel]
  eat: [snack, fruit, food]
  cut: [knife, scissors]
  carry: [tray, box, basket]
  pour: [bottle, jug, kettle]

# "put it back": return the object to where it stood before the robot moved it
return_words: [back]

# "a fruit that isn't an apple or a banana": words that list alternatives
alternatives: ["or", nor]

# "pick up the red cup, no, the blue cup": the object after the last of these replaces the one before
corrections: ["no", sorry, i mean, rather, actually, or rather]

# "put it down": set it on whatever is under it
down_words: [down]

# "an unhealthy snack", "a non-caffeinated drink": prefixes that negate a yes/no attribute
negative_prefixes: [un, non-, non]
