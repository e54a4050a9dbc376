# A two-question quiz: variables, guards, appraisal events and scene changes.
name: quiz
start: ask_capital
variables:
  score: 0
scenes:
  ask_capital:
    on_enter:
      - say: "First question: [pause 0.3] what is the capital of France?"
    triggers:
      - input: "paris"
        do:
          - add: {var: score, by: 1}
          - event: {name: praise_user, values: {desirability: 0.8, praiseworthiness: 0.5}}
          - say: "Right! [joy 0.9] [nod]"
          - goto: ask_sum
      - input: ".+"
        do:
          - event: {name: user_wrong, values: {desirability: -0.3}}
          - say: "Not quite, [shake] it is Paris."
          - goto: ask_sum
      - after: 15
        do:
          - say: "Take a guess!"
  ask_sum:
    on_enter:
      - say: "Second question: what is two plus two?"
    triggers:
      - input: "\\b(4|four)\\b"
        do:
          - add: {var: score, by: 1}
          - say: "Correct! [joy 0.9]"
          - goto: result
      - input: ".+"
        do:
          # An appraisal event rather than an emotion mark: every emotion model appraises it (OCC
          # as distress, Ekman as sadness), where a mark must name an emotion of the model in use.
          - event: {name: user_wrong, values: {desirability: -0.3}}
          - say: "It is four."
          - goto: result
  result:
    on_enter:
      - say: "You scored {score} out of 2."
    triggers:
      - input: "again|restart"
        if: "score >= 0"
        do:
          - set: {var: score, value: "0"}
          - goto: ask_capital
