# Task selection: a parsed task -> the behaviour tree that runs it (a file in trees/) and what it needs.
# needs: the intent slots the tree takes as parameters; a missing one makes the robot ask.
# destination_default: what a missing destination means ("bring the cup" = bring it to the user).
tasks:
  pick_up:
    tree: pick_up
    needs: [target]
    kind: simple_action
  place:
    tree: place
    needs: [target, destination]
    kind: simple_action
  move:
    tree: place
    needs: [target, destination]
    kind: simple_action
  bring:
    tree: bring
    needs: [target]
    destination_default: user
    kind: simple_action

# The tree that asks a person a question instead of acting.
clarify:
  tree: clarify
