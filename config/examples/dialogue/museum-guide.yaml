# A museum guide at the entrance of a painting gallery: a designer's dialogue script.
# It greets the visitor, offers two tours, remembers which rooms were seen, answers the ticket
# question in any scene, and says goodbye. Format: agent/docs/dialogue-scripts.md.
#
#   mien script check config/examples/dialogue/museum-guide.yaml
#   mien script run config/examples/dialogue/museum-guide.yaml \
#     --input "hello" --input "the old masters, please" --input "next" --input "bye" -o guide.mp4
#
# Emotion marks use `joy` only, which every shipped emotion model has (OCC in `mien serve`,
# Ekman in `mien script run`); disappointment is an appraisal event, which every model appraises.
name: museum-guide
start: entrance

variables:
  rooms_seen: 0     # a number: how many rooms the visitor was shown
  tour: none        # text: the tour chosen

scenes:
  entrance:
    on_enter:
      - say: "Welcome to the gallery! [joy 0.6] [nod] Would you like the old masters or the modern wing?"
    triggers:
      - input: "\\b(hello|hi|good (morning|afternoon))\\b"
        do:
          - say: "Hello! [joy 0.4] Old masters, or modern art?"
      - input: "\\b(old|masters|classic)"
        do:
          - set: {var: tour, value: "old masters"}
          - goto: old_masters
      - input: "\\b(modern|new|contemporary)\\b"
        do:
          - set: {var: tour, value: modern}
          - goto: modern_wing
      - input: "\\b(ticket|price|cost)"
        do:
          - say: "Entry is free today. [nod]"
      - input: "\\b(bye|goodbye|no thanks)\\b"
        do:
          - event: {name: visitor_declines, values: {desirability: -0.2}}
          - goto: farewell
      - after: 10
        do:
          - gesture: look_away
          - wait: 0.5
          - gesture: look_at
          - say: "Take your time. [pause 0.3] Old masters or modern?"

  old_masters:
    on_enter:
      - add: {var: rooms_seen, by: 1}
      - say: "Here is a Vermeer. [pause 0.2] Notice the light from the window."
    triggers:
      - input: "\\b(next|more|go on)\\b"
        if: "rooms_seen < 2"
        do:
          - add: {var: rooms_seen, by: 1}
          - say: "And this is a Rembrandt self-portrait. [nod]"
      - input: "\\b(next|more|go on)\\b"
        do:
          - say: "That was the last room of the {tour} tour. [joy 0.5]"
          - goto: farewell
      - input: "\\b(modern|switch)\\b"
        do:
          - set: {var: tour, value: modern}
          - goto: modern_wing
      - input: "\\b(bye|goodbye|enough)\\b"
        do:
          - goto: farewell

  modern_wing:
    on_enter:
      - add: {var: rooms_seen, by: 1}
      - say: "This is the modern wing. [joy 0.3] The big canvas is by Rothko."
    triggers:
      - input: "\\b(next|more|go on)\\b"
        do:
          - say: "That was the whole {tour} wing. [nod]"
          - goto: farewell
      - input: "\\b(bye|goodbye|enough)\\b"
        do:
          - goto: farewell
      - event: gallery_closing
        do:
          - say: "The gallery closes in ten minutes."
          - goto: farewell

  farewell:
    on_enter:
      - say: "Thank you for visiting. You saw {rooms_seen} rooms. [joy 0.5] Goodbye!"
    triggers:
      - input: "\\b(again|restart)\\b"
        if: "rooms_seen >= 0"
        do:
          - set: {var: rooms_seen, value: 0}
          - goto: entrance
