# Condition "praise" of the feedback study (README.md): a participant hands in a report, hopes for
# a good review, gets it, and is complimented by a colleague they like.
# Kind: emotion-events (`mien --dump-default-config emotion-events` lists every key).
description: "Feedback study, praise condition"
relations: {colleague: 0.6}
events:
  - {time: 2.0, label: "report handed in", goal: review, prospect: pending, desirability: 0.7, likelihood: 0.5}
  - {time: 8.0, label: "review is good", goal: review, prospect: confirmed}
  - {time: 12.0, label: "colleague praises the report", agent: other, other: colleague, praiseworthiness: 0.7, desirability: 0.5}
  - {time: 18.0, label: "small win", desirability: 0.4}
