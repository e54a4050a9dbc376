# Participant profile "neurotic" of the feedback study (README.md): Big Five traits in [-1, 1].
# Kind: emotion-personality. Neurotic and reserved: an unpleasant, anxious default mood in which
# negative emotions weigh more.
name: neurotic
description: "Neurotic, reserved"
traits: {openness: 0.0, conscientiousness: 0.0, extraversion: -0.5, agreeableness: 0.0, neuroticism: 0.8}
