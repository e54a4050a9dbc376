// Expansion of the high-level FAPs 1 (viseme) and 2 (expression) into low-level FAP values,
// through tables the caller supplies (the standard leaves their geometry to the decoder).
//
// Blend formulas of ISO/IEC 14496-2 for FAPs 1 and 2 (docs/mpeg4.md §4):
//   FAP 1: visemes[select1] * blend/63 + visemes[select2] * (1 - blend/63)
//   FAP 2: expressions[select1] * intensity1/63 + expressions[select2] * intensity2/63
// The frame's own low-level FAPs are added on top. Per-frame code: no allocation, no throw.
#pragma once

#include <array>

#include "face/fap_file.h"
#include "face/fap_table.h"

namespace mien::face {

struct HighLevelTables {
  std::array<FapValues, 15> visemes{};     // index = viseme number 0..14 (visemes.csv), FAPU values
  std::array<FapValues, 7> expressions{};  // index = expression number 0..6 (expressions.csv), FAPU values
};

// Low-level FAP values (FAPU, AU for angles) of `frame`: the masked low-level values plus the
// blended viseme (when FAP 1 is masked) and expression (when FAP 2 is masked). Slots 0 and 1 of
// the result are 0. Out-of-range selections (a viseme above 14, an expression above 6) count as 0
// ("none", "neutral"); blend and intensities are clamped to 0..63.
FapValues expandHighLevel(const FapFrame& frame, const HighLevelTables& tables);

}  // namespace mien::face
