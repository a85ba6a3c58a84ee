name: clarify
doc: Ask the person a question instead of acting, and hold still.
params:
  question: {required: true, doc: the question to ask}
root:
  fallback:
    name: ask_or_hold
    memory: true
    children:
      - safety:
          child:
            ask: {question: $question}
      - safety:
          child:
            hold_position: {}
