#include "face/fap_table.h"

#include <cassert>

namespace mien::face {
namespace {

// The FAP table of ISO/IEC 14496-2 Annex C (docs/mpeg4.md §3). Columns: number, name, unit,
// motion, axis, sign, unidirectional, fdp, fdp2, group, quant_step, iframe_max, pframe_max.
constexpr std::array<FapInfo, kFapCount> kFaps{{
    {1, "viseme", FapUnit::kNone, Motion::kHighLevel, 0, 0, false, {}, {}, 1, 1, 0, 0},
    {2, "expression", FapUnit::kNone, Motion::kHighLevel, 0, 0, false, {}, {}, 1, 1, 0, 0},
    {3, "open_jaw", FapUnit::kMns, Motion::kTranslate, 1, -1, true, {2, 1}, {}, 2, 4, 1080, 360},
    {4, "lower_t_midlip", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {2, 2}, {}, 2, 2, 600, 180},
    {5, "raise_b_midlip", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 3}, {}, 2, 2, 1860, 600},
    {6, "stretch_l_cornerlip", FapUnit::kMw, Motion::kTranslate, 0, 1, false, {2, 4}, {}, 2, 2, 600, 180},
    {7, "stretch_r_cornerlip", FapUnit::kMw, Motion::kTranslate, 0, -1, false, {2, 5}, {}, 2, 2, 600, 180},
    {8, "lower_t_lip_lm", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {2, 6}, {}, 2, 2, 600, 180},
    {9, "lower_t_lip_rm", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {2, 7}, {}, 2, 2, 600, 180},
    {10, "raise_b_lip_lm", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 8}, {}, 2, 2, 1860, 600},
    {11, "raise_b_lip_rm", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 9}, {}, 2, 2, 1860, 600},
    {12, "raise_l_cornerlip", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 4}, {}, 2, 2, 600, 180},
    {13, "raise_r_cornerlip", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 5}, {}, 2, 2, 600, 180},
    {14, "thrust_jaw", FapUnit::kMns, Motion::kTranslate, 2, 1, true, {2, 1}, {}, 2, 1, 600, 180},
    {15, "shift_jaw", FapUnit::kMw, Motion::kTranslate, 0, -1, false, {2, 1}, {}, 2, 1, 1080, 360},
    {16, "push_b_lip", FapUnit::kMns, Motion::kTranslate, 2, 1, false, {2, 3}, {}, 2, 1, 1080, 360},
    {17, "push_t_lip", FapUnit::kMns, Motion::kTranslate, 2, 1, false, {2, 2}, {}, 2, 1, 1080, 360},
    {18, "depress_chin", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {2, 10}, {}, 2, 1, 420, 180},
    {19, "close_t_l_eyelid", FapUnit::kIrisd, Motion::kTranslate, 1, -1, false, {3, 1}, {}, 3, 1, 1080, 600},
    {20, "close_t_r_eyelid", FapUnit::kIrisd, Motion::kTranslate, 1, -1, false, {3, 2}, {}, 3, 1, 1080, 600},
    {21, "close_b_l_eyelid", FapUnit::kIrisd, Motion::kTranslate, 1, 1, false, {3, 3}, {}, 3, 1, 600, 240},
    {22, "close_b_r_eyelid", FapUnit::kIrisd, Motion::kTranslate, 1, 1, false, {3, 4}, {}, 3, 1, 600, 240},
    {23, "yaw_l_eyeball", FapUnit::kAu, Motion::kRotate, 1, 1, false, {}, {}, 3, 128, 1200, 420},
    {24, "yaw_r_eyeball", FapUnit::kAu, Motion::kRotate, 1, 1, false, {}, {}, 3, 128, 1200, 420},
    {25, "pitch_l_eyeball", FapUnit::kAu, Motion::kRotate, 0, 1, false, {}, {}, 3, 128, 900, 300},
    {26, "pitch_r_eyeball", FapUnit::kAu, Motion::kRotate, 0, 1, false, {}, {}, 3, 128, 900, 300},
    {27, "thrust_l_eyeball", FapUnit::kEs, Motion::kTranslate, 2, 1, false, {}, {}, 3, 1, 600, 180},
    {28, "thrust_r_eyeball", FapUnit::kEs, Motion::kTranslate, 2, 1, false, {}, {}, 3, 1, 600, 180},
    {29, "dilate_l_pupil", FapUnit::kIrisd, Motion::kScale, 0, 1, false, {3, 5}, {}, 3, 1, 420, 120},
    {30, "dilate_r_pupil", FapUnit::kIrisd, Motion::kScale, 0, 1, false, {3, 6}, {}, 3, 1, 420, 120},
    {31, "raise_l_i_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 1}, {}, 4, 2, 900, 360},
    {32, "raise_r_i_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 2}, {}, 4, 2, 900, 360},
    {33, "raise_l_m_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 3}, {}, 4, 2, 900, 360},
    {34, "raise_r_m_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 4}, {}, 4, 2, 900, 360},
    {35, "raise_l_o_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 5}, {}, 4, 2, 900, 360},
    {36, "raise_r_o_eyebrow", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {4, 6}, {}, 4, 2, 900, 360},
    {37, "squeeze_l_eyebrow", FapUnit::kEs, Motion::kTranslate, 0, -1, false, {4, 1}, {}, 4, 1, 900, 300},
    {38, "squeeze_r_eyebrow", FapUnit::kEs, Motion::kTranslate, 0, 1, false, {4, 2}, {}, 4, 1, 900, 300},
    {39, "puff_l_cheek", FapUnit::kEs, Motion::kTranslate, 0, 1, false, {5, 1}, {}, 5, 2, 900, 300},
    {40, "puff_r_cheek", FapUnit::kEs, Motion::kTranslate, 0, -1, false, {5, 2}, {}, 5, 2, 900, 300},
    {41, "lift_l_cheek", FapUnit::kEns, Motion::kTranslate, 1, 1, true, {5, 3}, {}, 5, 2, 600, 180},
    {42, "lift_r_cheek", FapUnit::kEns, Motion::kTranslate, 1, 1, true, {5, 4}, {}, 5, 2, 600, 180},
    {43, "shift_tongue_tip", FapUnit::kMw, Motion::kTranslate, 0, -1, false, {6, 1}, {}, 6, 1, 1080, 420},
    {44, "raise_tongue_tip", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {6, 1}, {}, 6, 1, 1080, 420},
    {45, "thrust_tongue_tip", FapUnit::kMw, Motion::kTranslate, 2, 1, false, {6, 1}, {}, 6, 1, 1080, 420},
    {46, "raise_tongue", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {6, 2}, {}, 6, 1, 1080, 420},
    {47, "tongue_roll", FapUnit::kAu, Motion::kCurl, 2, 1, true, {6, 3}, {6, 4}, 6, 512, 1080, 420},
    {48, "head_pitch", FapUnit::kAu, Motion::kRotate, 0, 1, false, {}, {}, 7, 170, 1860, 600},
    {49, "head_yaw", FapUnit::kAu, Motion::kRotate, 1, 1, false, {}, {}, 7, 170, 1860, 600},
    {50, "head_roll", FapUnit::kAu, Motion::kRotate, 2, 1, false, {}, {}, 7, 170, 1860, 600},
    {51, "lower_t_midlip_o", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {8, 1}, {}, 8, 2, 600, 180},
    {52, "raise_b_midlip_o", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {8, 2}, {}, 8, 2, 1860, 600},
    {53, "stretch_l_cornerlip_o", FapUnit::kMw, Motion::kTranslate, 0, 1, false, {8, 3}, {}, 8, 2, 600, 180},
    {54, "stretch_r_cornerlip_o", FapUnit::kMw, Motion::kTranslate, 0, -1, false, {8, 4}, {}, 8, 2, 600, 180},
    {55, "lower_t_lip_lm_o", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {8, 5}, {}, 8, 2, 600, 180},
    {56, "lower_t_lip_rm_o", FapUnit::kMns, Motion::kTranslate, 1, -1, false, {8, 6}, {}, 8, 2, 600, 180},
    {57, "raise_b_lip_lm_o", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {8, 7}, {}, 8, 2, 1860, 600},
    {58, "raise_b_lip_rm_o", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {8, 8}, {}, 8, 2, 1860, 600},
    {59, "raise_l_cornerlip_o", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {8, 3}, {}, 8, 2, 600, 180},
    {60, "raise_r_cornerlip_o", FapUnit::kMns, Motion::kTranslate, 1, 1, false, {8, 4}, {}, 8, 2, 600, 180},
    {61, "stretch_l_nose", FapUnit::kEns, Motion::kTranslate, 0, 1, false, {9, 1}, {}, 9, 1, 540, 120},
    {62, "stretch_r_nose", FapUnit::kEns, Motion::kTranslate, 0, -1, false, {9, 2}, {}, 9, 1, 540, 120},
    {63, "raise_nose", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {9, 3}, {}, 9, 1, 680, 180},
    {64, "bend_nose", FapUnit::kEns, Motion::kTranslate, 0, -1, false, {9, 3}, {}, 9, 1, 900, 180},
    {65, "raise_l_ear", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {10, 1}, {}, 10, 1, 900, 240},
    {66, "raise_r_ear", FapUnit::kEns, Motion::kTranslate, 1, 1, false, {10, 2}, {}, 10, 1, 900, 240},
    {67, "pull_l_ear", FapUnit::kEns, Motion::kTranslate, 0, 1, false, {10, 3}, {}, 10, 1, 900, 300},
    {68, "pull_r_ear", FapUnit::kEns, Motion::kTranslate, 0, -1, false, {10, 4}, {}, 10, 1, 900, 300},
}};

static_assert([] {
  for (int i = 0; i < kFapCount; ++i) {
    if (kFaps[i].number != i + 1) return false;
  }
  return true;
}());

}  // namespace

std::span<const FapInfo, kFapCount> fapTable() { return kFaps; }

const FapInfo& fapInfo(int number) {
  assert(number >= 1 && number <= kFapCount && "face::fapInfo(): FAP number, expected 1..68");
  return kFaps[static_cast<std::size_t>(number - 1)];
}

std::optional<int> findFap(std::string_view name) {
  for (const FapInfo& fap : kFaps) {
    if (fap.name == name) return fap.number;
  }
  return std::nullopt;
}

std::string_view unitName(FapUnit unit) {
  switch (unit) {
    case FapUnit::kNone: return "none";
    case FapUnit::kIrisd: return "IRISD";
    case FapUnit::kEs: return "ES";
    case FapUnit::kEns: return "ENS";
    case FapUnit::kMns: return "MNS";
    case FapUnit::kMw: return "MW";
    case FapUnit::kAu: return "AU";
  }
  return "none";
}

}  // namespace mien::face
