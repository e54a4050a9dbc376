# Condition "criticism" of the feedback study (README.md): the same report and the same people as
# events-praise.yaml, at the same times, but the review is bad and the colleague blames the
# participant for it.
# Kind: emotion-events (`mien --dump-default-config emotion-events` lists every key).
description: "Feedback study, criticism condition"
relations: {colleague: 0.6}
events:
  - {time: 2.0, label: "report handed in", goal: review, prospect: pending, desirability: 0.7, likelihood: 0.5}
  - {time: 8.0, label: "review is bad", goal: review, prospect: disconfirmed}
  - {time: 12.0, label: "colleague criticises the report", agent: other, other: colleague, praiseworthiness: -0.7, desirability: -0.5}
  - {time: 18.0, label: "small setback", desirability: -0.4}
