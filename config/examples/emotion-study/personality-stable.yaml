# Participant profile "stable" of the feedback study (README.md): Big Five traits in [-1, 1].
# Kind: emotion-personality. Emotionally stable, outgoing and agreeable: a pleasant default mood.
name: stable
description: "Emotionally stable, outgoing, agreeable"
traits: {openness: 0.3, conscientiousness: 0.5, extraversion: 0.5, agreeableness: 0.5, neuroticism: -0.6}
