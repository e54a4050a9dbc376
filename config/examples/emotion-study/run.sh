#!/usr/bin/env bash
# Runs the feedback study (README.md): every condition (events-*.yaml) with every participant
# profile (personality-*.yaml) through `mien emotion simulate`, one CSV and one SVG plot each.
#
#   config/examples/emotion-study/run.sh OUT_DIR [MIEN]
#
# OUT_DIR/CONDITION-PROFILE.csv and .svg; MIEN is the mien executable (default: mien on PATH).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: run.sh OUT_DIR [MIEN]}
mien=${2:-mien}
mkdir -p "$out"
for events in "$here"/events-*.yaml; do
  condition=$(basename "$events" .yaml)
  condition=${condition#events-}
  for personality in "$here"/personality-*.yaml; do
    profile=$(basename "$personality" .yaml)
    profile=${profile#personality-}
    "$mien" emotion simulate --model occ --personality "$personality" --events "$events" \
      --rate 10 --duration 30 --csv "$out/$condition-$profile.csv" --plot "$out/$condition-$profile.svg"
    echo "$out/$condition-$profile.csv"
  done
done
