# Confidence thresholds (DESIGN.md "Decision semantics").
#   overall >= high            -> level "high", act
#   medium <= overall < high   -> level "medium", act
#   low <= overall < medium    -> level "low", act only with requires_confirmation: true
#   overall < low              -> level "very_low", ask
confidence:
  high: 0.9
  medium: 0.7
  low: 0.5
  # overall = weighted geometric mean of the three parts
  weights: {perception: 1.0, language: 1.0, grounding: 1.0}

language:
  # each word the lexicon does not know multiplies the language confidence by (1 - penalty)
  unknown_word_penalty: 0.1
  # each word taken as a near-spelling of a known word ("botle" -> bottle) costs this much
  repaired_word_penalty: 0.05

grounding:
  # a definite reference is ambiguous when the runner-up scores at least this fraction of the best
  ambiguity_ratio: 0.85
  # candidates scoring below this are not considered to fit at all
  min_score: 0.35
  # how much each kind of noun match is worth
  noun_scores: {class: 1.0, alias: 0.95, category: 0.8, generic: 0.6}
