# Ekman's six basic emotions with a single good/bad mood axis (the mood of Egges, Kshirsagar and
# Magnenat-Thalmann's prototype). Equations: emotion/engine.h; every key documented by
# `mien --dump-default-config emotion-model`. Personality: OCEAN in [-1, 1] (the in-code default).
name: ekman
description: "Ekman's six basic emotions, one good/bad mood axis, OCEAN personality"

# One bipolar mood axis. Its default follows Mehrabian's pleasure row (ocean_to_pad.csv).
mood:
  - name: good_bad
    from_personality: {extraversion: 0.21, agreeableness: 0.59, neuroticism: -0.19}
    half_life: 120

# valence drives inhibition; mood: how each emotion pushes the good/bad axis.
emotions:
  - {name: joy, valence: positive, half_life: 5, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {good_bad: 0.3}, mood: {good_bad: 0.5}}
  - {name: sadness, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {good_bad: -0.3}, mood: {good_bad: -0.5}}
  - {name: anger, valence: negative, half_life: 6, traits: {agreeableness: -0.3, neuroticism: 0.2}, mood_congruence: {good_bad: -0.2}, mood: {good_bad: -0.4}}
  - {name: fear, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {neuroticism: 0.4}, mood_congruence: {good_bad: -0.2}, mood: {good_bad: -0.5}}
  - {name: disgust, valence: negative, half_life: 4, traits: {openness: -0.2}, mood: {good_bad: -0.3}}
  - {name: surprise, valence: neutral, half_life: 1.5, traits: {openness: 0.2}}

update: {mood_gain: 0.3, mood_gain_traits: {neuroticism: 0.3}, inhibition: 0.2, saturation: clip}

# OCC-style appraisal folded onto six emotions. On resolution, likelihood is the prior one.
appraisal:
  - {emotion: joy, prospect: [none, confirmed], positive: [desirability], factors: [desirability, importance]}
  - {emotion: joy, positive: [desirability_for_other, liking], factors: [desirability_for_other, liking, importance], gain: 0.6}
  - {emotion: joy, agent: self, positive: [praiseworthiness], factors: [praiseworthiness], gain: 0.5}
  - {emotion: joy, positive: [appealingness], factors: [appealingness], gain: 0.5}
  - {emotion: sadness, prospect: [none, confirmed], negative: [desirability], factors: [desirability, importance]}
  - {emotion: sadness, prospect: [disconfirmed], positive: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: sadness, positive: [liking], negative: [desirability_for_other], factors: [desirability_for_other, liking, importance], gain: 0.6}
  - {emotion: sadness, agent: self, negative: [praiseworthiness], factors: [praiseworthiness], gain: 0.5}
  - {emotion: fear, prospect: [pending], negative: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: anger, agent: other, negative: [praiseworthiness], factors: [praiseworthiness], gain: 0.8}
  - {emotion: anger, agent: other, negative: [praiseworthiness, desirability], factors: [praiseworthiness, desirability, importance]}
  - {emotion: disgust, negative: [appealingness], factors: [appealingness]}
  - {emotion: surprise, prospect: [confirmed, disconfirmed], factors: [likelihood], gain: 0.6}

# The Ekman FAP profiles (as the in-code defaults, FAPU at weight 1), each driven by its emotion.
expressions:
  - {name: joy, mpeg4_code: 1, faps: {4: -80, 5: -40, 6: 120, 7: 120, 8: -100, 9: -100, 12: 330, 13: 330, 21: 150, 22: 150, 41: 120, 42: 120, 51: -80, 52: -40, 53: 120, 54: 120, 55: -100, 56: -100, 59: 330, 60: 330}, from_emotions: {joy: 1}, from_mood: {good_bad: 0.2}}
  - {name: sadness, mpeg4_code: 2, faps: {5: 60, 12: -200, 13: -200, 19: 120, 20: 120, 31: 200, 32: 200, 33: -80, 34: -80, 35: -60, 36: -60, 37: 80, 38: 80, 52: 60, 59: -200, 60: -200}, from_emotions: {sadness: 1}, from_mood: {good_bad: -0.2}}
  - {name: anger, mpeg4_code: 3, faps: {6: -80, 7: -80, 12: -80, 13: -80, 19: -150, 20: -150, 21: 150, 22: 150, 31: -200, 32: -200, 33: -150, 34: -150, 35: -60, 36: -60, 37: 120, 38: 120, 53: -80, 54: -80, 59: -80, 60: -80}, from_emotions: {anger: 1}}
  - {name: fear, mpeg4_code: 4, faps: {3: 200, 6: 100, 7: 100, 19: -200, 20: -200, 31: 200, 32: 200, 33: 80, 34: 80, 35: 150, 36: 150, 37: 100, 38: 100, 53: 100, 54: 100}, from_emotions: {fear: 1}}
  - {name: disgust, mpeg4_code: 5, faps: {4: -80, 5: -150, 8: -120, 9: -120, 10: -150, 11: -150, 12: -100, 13: -100, 21: 120, 22: 120, 33: -80, 34: -80, 51: -80, 52: -150, 55: -120, 56: -120, 59: -100, 60: -100, 61: 100, 62: 100, 63: 150}, from_emotions: {disgust: 1}}
  - {name: surprise, mpeg4_code: 6, faps: {3: 300, 4: -80, 5: -150, 19: -250, 20: -250, 31: 250, 32: 250, 33: 250, 34: 250, 35: 250, 36: 250, 51: -80, 52: -150}, from_emotions: {surprise: 1}}
