#!/usr/bin/env bash
# Side-by-side frames of the procedural head (left) and the default head (right) in the five golden
# poses of tests/render/render_test.cpp: neutral, joy, surprise, speech with the jaw open, blink.
#
#   docs/compare-heads.sh [OUT_DIR] [MIEN]     (defaults: out/compare, build/release/mien)
#
# Writes OUT_DIR/compare_<pose>.png, each 1024x512: `mien render` of a five-frame FAP file at
# 512x512 with 4x MSAA (the goldens' size and sampling) for each head, joined by ffmpeg's hstack.
# Needs ffmpeg on PATH (mien already does, for video). docs/rendering.md §4 shows the result.
set -euo pipefail
out=${1:-out/compare}
mien=${2:-build/release/mien}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The poses, as FAP number=value (FAPU), the same values as render_test's DefaultHeadGolden cases.
poses=(neutral joy surprise speech_jaw_open blink)
declare -A faps=(
  [neutral]=""
  [joy]="6=150 7=150 53=150 54=150 12=250 13=250 59=250 60=250 41=300 42=300 21=200 22=200 3=150"
  [surprise]="31=250 32=250 33=300 34=300 35=250 36=250 19=-250 20=-250 3=500"
  [speech_jaw_open]="3=650 4=-80 6=60 7=60"
  [blink]="19=1024 20=1024"
)

# One frame per pose, every FAP from 3 to 68 masked (docs/mpeg4.md §6: FAPs 1 and 2 are left out).
{
  echo "2.1 compare-heads 25 ${#poses[@]}"
  for frame in "${!poses[@]}"; do
    declare -A value=()
    for pair in ${faps[${poses[$frame]}]}; do value[${pair%%=*}]=${pair#*=}; done
    mask="0 0" line="$frame"
    for fap in $(seq 3 68); do
      mask+=" 1"
      line+=" ${value[$fap]:-0}"
    done
    echo "$mask"
    echo "$line"
    unset value
  done
} > "$work/poses.fap"

for model in procedural default; do
  "$mien" render "$work/poses.fap" --model "$model" --msaa 4 --png-dir "$work/$model" --progress never >/dev/null
done
for frame in "${!poses[@]}"; do
  png=$(printf 'frame_%05d.png' "$frame")
  ffmpeg -v error -y -i "$work/procedural/$png" -i "$work/default/$png" -filter_complex hstack \
    "$out/compare_${poses[$frame]}.png"
  echo "$out/compare_${poses[$frame]}.png"
done
