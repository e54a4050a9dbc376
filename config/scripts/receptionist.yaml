# A receptionist who greets visitors, answers two questions and says goodbye.
# Format: agent/docs/dialogue-scripts.md. Check it with `mien script check config/scripts/receptionist.yaml`.
name: receptionist
start: lobby

variables:
  visits: 0          # a number: numeric variable (add, <, >= ...)
  visitor: friend    # text: text variable (set, ==, !=)

scenes:
  lobby:
    on_enter:
      - say: "Good morning, and welcome! [joy 0.5] [nod] How can I help you?"
    triggers:
      - input: "\\b(hello|hi|hey)\\b"
        if: "visits < 3"
        do:
          - add: {var: visits, by: 1}
          - say: "Hello again, {visitor}. [nod]"
      - input: "\\b(hello|hi|hey)\\b"          # the same words, once the guard above fails
        do:
          - say: "We keep meeting like this! [joy 0.8]"
      - input: "my name is (\\w+)"
        do:
          - set: {var: visitor, value: "guest"}
          - say: "Nice to meet you. [joy 0.6]"
      - input: "where|toilet|restroom"
        do:
          - gesture: look_away
          - say: "Down the corridor, [pause 0.3] second door on the left."
          - gesture: look_at
      - input: "\\b(bye|goodbye)\\b"
        do:
          - goto: farewell
      - event: visitor_left                    # sent by the application
        do:
          - goto: farewell
      - after: 8                               # eight quiet seconds
        do:
          - gesture: look_away
      - after: 20
        do:
          - say: "Take your time. [joy 0.3]"

  farewell:
    on_enter:
      - event: {name: goodbye, values: {desirability: -0.2}}
      # A parting smile: expressions and marks name an emotion of both default models (OCC for
      # mien serve, Ekman for mien script run): joy, anger or fear.
      - expression: {name: joy, intensity: 0.3, duration: 2}
      - say: "Goodbye, {visitor}! [nod] Have a lovely day."
      - wait: 1.5
      - goto: lobby
