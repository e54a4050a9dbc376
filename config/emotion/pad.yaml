# A dimensional model: the emotion state itself is a point in pleasure-arousal-dominance space
# (Mehrabian and Russell 1974), each axis bipolar in [-1, 1], over a slower PAD mood.
# Equations: emotion/engine.h; every key: `mien --dump-default-config emotion-model`.
# Personality (OCEAN) and mood (PAD, default mood after Mehrabian 1996) are the in-code defaults.
name: pad
description: "Pleasure, arousal and dominance as emotion axes over a PAD mood, OCEAN personality"

emotions:
  - {name: pleasure, low: -1, high: 1, half_life: 5, traits: {extraversion: 0.2, neuroticism: 0.1}, mood: {pleasure: 1}}
  - {name: arousal, low: -1, high: 1, half_life: 3, traits: {neuroticism: 0.3}, mood: {arousal: 1}}
  - {name: dominance, low: -1, high: 1, half_life: 5, traits: {extraversion: 0.2}, mood: {dominance: 1}}

update: {mood_gain: 0.3, inhibition: 0, saturation: soft}

# Signed rules: gain < 0 moves an axis down. On resolution, likelihood is the prior one.
appraisal:
  - {emotion: pleasure, prospect: [none, confirmed], positive: [desirability], factors: [desirability, importance]}
  - {emotion: pleasure, prospect: [none, confirmed], negative: [desirability], factors: [desirability, importance], gain: -1}
  - {emotion: pleasure, prospect: [pending], positive: [desirability], factors: [desirability, likelihood, importance], gain: 0.5}
  - {emotion: pleasure, prospect: [pending], negative: [desirability], factors: [desirability, likelihood, importance], gain: -0.5}
  - {emotion: pleasure, prospect: [disconfirmed], positive: [desirability], factors: [desirability, likelihood, importance], gain: -0.8}
  - {emotion: pleasure, prospect: [disconfirmed], negative: [desirability], factors: [desirability, likelihood, importance], gain: 0.8}
  - {emotion: arousal, factors: [desirability, importance], gain: 0.4}
  - {emotion: arousal, prospect: [pending], negative: [desirability], factors: [desirability, likelihood], gain: 0.5}
  - {emotion: pleasure, positive: [desirability_for_other, liking], factors: [desirability_for_other, liking], gain: 0.5}
  - {emotion: pleasure, positive: [liking], negative: [desirability_for_other], factors: [desirability_for_other, liking], gain: -0.5}
  - {emotion: pleasure, positive: [praiseworthiness], factors: [praiseworthiness], gain: 0.5}
  - {emotion: pleasure, negative: [praiseworthiness], factors: [praiseworthiness], gain: -0.5}
  - {emotion: dominance, agent: self, positive: [praiseworthiness], factors: [praiseworthiness], gain: 0.5}
  - {emotion: dominance, agent: self, negative: [praiseworthiness], factors: [praiseworthiness], gain: -0.5}
  - {emotion: dominance, agent: other, negative: [praiseworthiness], factors: [praiseworthiness], gain: 0.3}
  - {emotion: dominance, prospect: [pending], negative: [desirability], factors: [desirability, likelihood], gain: -0.5}
  - {emotion: pleasure, positive: [appealingness], factors: [appealingness], gain: 0.6}
  - {emotion: pleasure, negative: [appealingness], factors: [appealingness], gain: -0.6}

# The Ekman profiles (in-code defaults) weighted from the PAD point (Mehrabian's octants).
expressions:
  - {name: joy, mpeg4_code: 1, faps: {4: -80, 5: -40, 6: 120, 7: 120, 8: -100, 9: -100, 12: 330, 13: 330, 21: 150, 22: 150, 41: 120, 42: 120, 51: -80, 52: -40, 53: 120, 54: 120, 55: -100, 56: -100, 59: 330, 60: 330}, from_emotions: {pleasure: 1}}
  - {name: sadness, mpeg4_code: 2, faps: {5: 60, 12: -200, 13: -200, 19: 120, 20: 120, 31: 200, 32: 200, 33: -80, 34: -80, 35: -60, 36: -60, 37: 80, 38: 80, 52: 60, 59: -200, 60: -200}, from_emotions: {pleasure: -0.7, arousal: -0.5}}
  - {name: anger, mpeg4_code: 3, faps: {6: -80, 7: -80, 12: -80, 13: -80, 19: -150, 20: -150, 21: 150, 22: 150, 31: -200, 32: -200, 33: -150, 34: -150, 35: -60, 36: -60, 37: 120, 38: 120, 53: -80, 54: -80, 59: -80, 60: -80}, from_emotions: {pleasure: -0.6, arousal: 0.4, dominance: 0.5}}
  - {name: fear, mpeg4_code: 4, faps: {3: 200, 6: 100, 7: 100, 19: -200, 20: -200, 31: 200, 32: 200, 33: 80, 34: 80, 35: 150, 36: 150, 37: 100, 38: 100, 53: 100, 54: 100}, from_emotions: {pleasure: -0.6, arousal: 0.5, dominance: -0.6}}
  - {name: disgust, mpeg4_code: 5, faps: {4: -80, 5: -150, 8: -120, 9: -120, 10: -150, 11: -150, 12: -100, 13: -100, 21: 120, 22: 120, 33: -80, 34: -80, 51: -80, 52: -150, 55: -120, 56: -120, 59: -100, 60: -100, 61: 100, 62: 100, 63: 150}, from_emotions: {pleasure: -0.5, arousal: -0.2, dominance: 0.3}}
  - {name: surprise, mpeg4_code: 6, faps: {3: 300, 4: -80, 5: -150, 19: -250, 20: -250, 31: 250, 32: 250, 33: 250, 34: 250, 35: 250, 36: 250, 51: -80, 52: -150}, from_emotions: {arousal: 0.7, pleasure: 0.1}}
