# How the expressions of the emotion model shape speech (kind: speech-articulation,
# `mien config dump speech-articulation`). The expressions' own FAPs live in the emotion model
# (config/emotion/*.yaml); this file only says how each one, at its current weight w, changes
# articulation:
#   jaw_scale:   speech open_jaw *= 1 + jaw_scale * w    (arousal widens the jaw range)
#   lip_tension: lip opening and protrusion *= 1 - lip_tension * w   (anger tightens the lips)
# Expressions of a custom model that are not listed here leave articulation alone.
expressions:
  joy: {jaw_scale: 0.2, lip_tension: 0}         # a lively, open mouth
  surprise: {jaw_scale: 0.3, lip_tension: 0}    # the jaw dropped
  anger: {jaw_scale: 0.1, lip_tension: 0.5}     # lips pressed, clipped speech
  sadness: {jaw_scale: -0.25, lip_tension: 0.1} # a slack, small jaw range
  fear: {jaw_scale: 0.2, lip_tension: 0.2}      # tense, stretched lips
  disgust: {jaw_scale: 0, lip_tension: 0.2}     # a curled, tight upper lip
