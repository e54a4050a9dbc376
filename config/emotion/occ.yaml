# OCC emotion model (Ortony, Clore and Collins 1988) with ALMA's 24 types (Gebhard 2005).
# Equations: emotion/engine.h. Every key: `mien --dump-default-config emotion-model`.
# This file is the in-code default written out; tests check that the two agree.
name: occ
description: "OCC (Ortony, Clore and Collins 1988) with ALMA's 24 types and PAD (Gebhard 2005), OCEAN personality"

# Personality p: OCEAN, each trait in [-1, 1] (0 = population mean).
personality:
  - {name: openness, low: -1, high: 1, doc: "Open to new experience (O)."}
  - {name: conscientiousness, low: -1, high: 1, doc: "Organised, dependable (C)."}
  - {name: extraversion, low: -1, high: 1, doc: "Outgoing, energetic (E)."}
  - {name: agreeableness, low: -1, high: 1, doc: "Friendly, compassionate (A)."}
  - {name: neuroticism, low: -1, high: 1, doc: "Prone to negative emotion (N); -N is emotional stability."}

# Mood m: PAD. Default mood m̄ = D·p after Mehrabian 1996 (ocean_to_pad.csv), with N read as
# the opposite of emotional stability: neurotic agents rest less pleased and more aroused.
mood:
  - {name: pleasure, low: -1, high: 1, from_personality: {extraversion: 0.21, agreeableness: 0.59, neuroticism: -0.19}, half_life: 120}
  - {name: arousal, low: -1, high: 1, from_personality: {openness: 0.15, agreeableness: 0.3, neuroticism: 0.57}, half_life: 120}
  - {name: dominance, low: -1, high: 1, from_personality: {openness: 0.25, conscientiousness: 0.17, extraversion: 0.6, agreeableness: -0.32}, half_life: 120}

# Emotions e in [0, 1]. mood: the ALMA PAD point of each type (occ_pad.csv), the direction it
# pushes the mood. traits / mood_congruence: gain = 1 + P·p + Q·m. half_life in seconds.
emotions:
  - {name: joy, high: 1, valence: positive, baseline_traits: {extraversion: 0.05}, half_life: 5, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.4, arousal: 0.2, dominance: 0.1}}
  - {name: distress, high: 1, valence: negative, baseline_traits: {neuroticism: 0.05}, half_life: 5, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.4, arousal: -0.2, dominance: -0.5}}
  - {name: hope, high: 1, valence: positive, half_life: 10, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.2, arousal: 0.2, dominance: -0.1}}
  - {name: fear, high: 1, valence: negative, baseline_traits: {neuroticism: 0.05}, half_life: 10, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.64, arousal: 0.6, dominance: -0.43}}
  - {name: satisfaction, high: 1, valence: positive, half_life: 6, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.3, arousal: -0.2, dominance: 0.4}}
  - {name: fears_confirmed, high: 1, valence: negative, half_life: 6, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.5, arousal: -0.3, dominance: -0.7}}
  - {name: relief, high: 1, valence: positive, half_life: 6, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.2, arousal: -0.3, dominance: 0.4}}
  - {name: disappointment, high: 1, valence: negative, half_life: 6, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.3, arousal: 0.1, dominance: -0.4}}
  - {name: happy_for, high: 1, valence: positive, half_life: 5, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2, agreeableness: 0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.4, arousal: 0.2, dominance: 0.2}}
  - {name: pity, high: 1, valence: negative, half_life: 5, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3, agreeableness: 0.2}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.4, arousal: -0.2, dominance: -0.5}}
  - {name: gloating, high: 1, valence: positive, half_life: 5, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2, agreeableness: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.3, arousal: -0.3, dominance: -0.1}}
  - {name: resentment, high: 1, valence: negative, half_life: 5, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3, agreeableness: -0.2}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.2, arousal: -0.3, dominance: -0.2}}
  - {name: pride, high: 1, valence: positive, half_life: 8, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.4, arousal: 0.3, dominance: 0.3}}
  - {name: shame, high: 1, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.3, arousal: 0.1, dominance: -0.6}}
  - {name: admiration, high: 1, valence: positive, half_life: 8, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.5, arousal: 0.3, dominance: -0.2}}
  - {name: reproach, high: 1, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.3, arousal: -0.1, dominance: 0.4}}
  - {name: gratification, high: 1, valence: positive, half_life: 8, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.6, arousal: 0.5, dominance: 0.4}}
  - {name: remorse, high: 1, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.3, arousal: 0.1, dominance: -0.6}}
  - {name: gratitude, high: 1, valence: positive, half_life: 8, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2, agreeableness: 0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.4, arousal: 0.2, dominance: -0.3}}
  - {name: anger, high: 1, valence: negative, half_life: 8, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.51, arousal: 0.59, dominance: 0.25}}
  - {name: love, high: 1, valence: positive, half_life: 15, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.3, arousal: 0.1, dominance: 0.2}}
  - {name: hate, high: 1, valence: negative, half_life: 15, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.6, arousal: 0.6, dominance: 0.3}}
  - {name: liking, high: 1, valence: positive, half_life: 10, half_life_traits: {extraversion: 0.2}, traits: {extraversion: 0.3, neuroticism: -0.2}, mood_congruence: {pleasure: 0.3}, mood: {pleasure: 0.4, arousal: 0.16, dominance: -0.24}}
  - {name: disliking, high: 1, valence: negative, half_life: 10, half_life_traits: {neuroticism: 0.3}, traits: {extraversion: -0.1, neuroticism: 0.3}, mood_congruence: {pleasure: -0.3}, mood: {pleasure: -0.4, arousal: 0.2, dominance: 0.1}}

# Ψ: mood gain, inhibition of the opposite valence, saturation (emotion/engine.h).
update: {mood_gain: 0.3, mood_gain_traits: {neuroticism: 0.3}, inhibition: 0.2, saturation: clip, max_prospects: 32}

# OCC appraisal rules. Intensity = gain * Π|factor| - threshold, when the event matches.
# On confirmed / disconfirmed events, likelihood is the prospect's last pending likelihood.
appraisal:
  - {emotion: joy, prospect: [none, confirmed], agent: any, positive: [desirability], factors: [desirability, importance]}
  - {emotion: distress, prospect: [none, confirmed], agent: any, negative: [desirability], factors: [desirability, importance]}
  - {emotion: hope, prospect: [pending], agent: any, positive: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: fear, prospect: [pending], agent: any, negative: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: satisfaction, prospect: [confirmed], agent: any, positive: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: fears_confirmed, prospect: [confirmed], agent: any, negative: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: relief, prospect: [disconfirmed], agent: any, negative: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: disappointment, prospect: [disconfirmed], agent: any, positive: [desirability], factors: [desirability, likelihood, importance]}
  - {emotion: happy_for, prospect: [any], agent: any, positive: [desirability_for_other, liking], factors: [desirability_for_other, liking, importance]}
  - {emotion: pity, prospect: [any], agent: any, positive: [liking], negative: [desirability_for_other], factors: [desirability_for_other, liking, importance]}
  - {emotion: gloating, prospect: [any], agent: any, negative: [desirability_for_other, liking], factors: [desirability_for_other, liking, importance]}
  - {emotion: resentment, prospect: [any], agent: any, positive: [desirability_for_other], negative: [liking], factors: [desirability_for_other, liking, importance]}
  - {emotion: pride, prospect: [any], agent: self, positive: [praiseworthiness], factors: [praiseworthiness]}
  - {emotion: shame, prospect: [any], agent: self, negative: [praiseworthiness], factors: [praiseworthiness]}
  - {emotion: admiration, prospect: [any], agent: other, positive: [praiseworthiness], factors: [praiseworthiness]}
  - {emotion: reproach, prospect: [any], agent: other, negative: [praiseworthiness], factors: [praiseworthiness]}
  - {emotion: gratification, prospect: [any], agent: self, positive: [praiseworthiness, desirability], factors: [praiseworthiness, desirability, importance]}
  - {emotion: remorse, prospect: [any], agent: self, negative: [praiseworthiness, desirability], factors: [praiseworthiness, desirability, importance]}
  - {emotion: gratitude, prospect: [any], agent: other, positive: [praiseworthiness, desirability], factors: [praiseworthiness, desirability, importance]}
  - {emotion: anger, prospect: [any], agent: other, negative: [praiseworthiness, desirability], factors: [praiseworthiness, desirability, importance]}
  - {emotion: love, prospect: [any], agent: any, positive: [appealingness], factors: [appealingness], threshold: 0.4}
  - {emotion: hate, prospect: [any], agent: any, negative: [appealingness], factors: [appealingness], threshold: 0.4}
  - {emotion: liking, prospect: [any], agent: any, positive: [appealingness], factors: [appealingness]}
  - {emotion: disliking, prospect: [any], agent: any, negative: [appealingness], factors: [appealingness]}

# Ekman expressions as MPEG-4 FAP profiles (FAP number: FAPU at weight 1), directions from the
# FACS prototypes (expressions_fap.csv). Weight = clamp(bias + E·e + F·m, 0, 1).
expressions:
  - name: joy
    mpeg4_code: 1
    faps: {4: -80, 5: -40, 6: 120, 7: 120, 8: -100, 9: -100, 12: 330, 13: 330, 21: 150, 22: 150, 41: 120, 42: 120, 51: -80, 52: -40, 53: 120, 54: 120, 55: -100, 56: -100, 59: 330, 60: 330}
    bias: 0
    from_emotions: {joy: 1, hope: 0.4, satisfaction: 0.8, relief: 0.6, happy_for: 0.8, gloating: 0.6, pride: 0.7, admiration: 0.6, gratification: 0.9, gratitude: 0.8, love: 0.8, liking: 0.5}
    from_mood: {pleasure: 0.3}
  - name: sadness
    mpeg4_code: 2
    faps: {5: 60, 12: -200, 13: -200, 19: 120, 20: 120, 31: 200, 32: 200, 33: -80, 34: -80, 35: -60, 36: -60, 37: 80, 38: 80, 52: 60, 59: -200, 60: -200}
    bias: 0
    from_emotions: {distress: 1, disappointment: 0.9, fears_confirmed: 0.6, pity: 0.8, shame: 0.7, remorse: 0.9, resentment: 0.3}
    from_mood: {pleasure: -0.3}
  - name: anger
    mpeg4_code: 3
    faps: {6: -80, 7: -80, 12: -80, 13: -80, 19: -150, 20: -150, 21: 150, 22: 150, 31: -200, 32: -200, 33: -150, 34: -150, 35: -60, 36: -60, 37: 120, 38: 120, 53: -80, 54: -80, 59: -80, 60: -80}
    bias: 0
    from_emotions: {anger: 1, reproach: 0.7, hate: 0.8, resentment: 0.6}
    from_mood: {}
  - name: fear
    mpeg4_code: 4
    faps: {3: 200, 6: 100, 7: 100, 19: -200, 20: -200, 31: 200, 32: 200, 33: 80, 34: 80, 35: 150, 36: 150, 37: 100, 38: 100, 53: 100, 54: 100}
    bias: 0
    from_emotions: {fear: 1, fears_confirmed: 0.6}
    from_mood: {}
  - name: disgust
    mpeg4_code: 5
    faps: {4: -80, 5: -150, 8: -120, 9: -120, 10: -150, 11: -150, 12: -100, 13: -100, 21: 120, 22: 120, 33: -80, 34: -80, 51: -80, 52: -150, 55: -120, 56: -120, 59: -100, 60: -100, 61: 100, 62: 100, 63: 150}
    bias: 0
    from_emotions: {disliking: 0.8, hate: 0.3, reproach: 0.3}
    from_mood: {}
  - name: surprise
    mpeg4_code: 6
    faps: {3: 300, 4: -80, 5: -150, 19: -250, 20: -250, 31: 250, 32: 250, 33: 250, 34: 250, 35: 250, 36: 250, 51: -80, 52: -150}
    bias: 0
    from_emotions: {relief: 0.3, disappointment: 0.3}
    from_mood: {}
expression_max_total: 1
