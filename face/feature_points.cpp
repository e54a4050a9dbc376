#include "face/feature_points.h"

#include <algorithm>
#include <array>
#include <charconv>

namespace mien::face {
namespace {

// The feature points of ISO/IEC 14496-2 Annex C (docs/mpeg4.md §9): id, description.
constexpr std::array<FdpInfo, kFdpCount> kFdps{{
    {{2, 1}, "Bottom of the chin"},
    {{2, 2}, "Middle point of the inner upper lip contour"},
    {{2, 3}, "Middle point of the inner lower lip contour"},
    {{2, 4}, "Left corner of the inner lip contour"},
    {{2, 5}, "Right corner of the inner lip contour"},
    {{2, 6}, "Inner upper lip contour, midway between 2.2 and 2.4"},
    {{2, 7}, "Inner upper lip contour, midway between 2.2 and 2.5"},
    {{2, 8}, "Inner lower lip contour, midway between 2.3 and 2.4"},
    {{2, 9}, "Inner lower lip contour, midway between 2.3 and 2.5"},
    {{2, 10}, "Chin boss (most prominent point of the chin)"},
    {{2, 11}, "Left corner of the chin"},
    {{2, 12}, "Right corner of the chin"},
    {{2, 13}, "Left corner (angle) of the jaw bone"},
    {{2, 14}, "Right corner (angle) of the jaw bone"},
    {{3, 1}, "Centre of the upper inner left eyelid"},
    {{3, 2}, "Centre of the upper inner right eyelid"},
    {{3, 3}, "Centre of the lower inner left eyelid"},
    {{3, 4}, "Centre of the lower inner right eyelid"},
    {{3, 5}, "Centre of the pupil of the left eye"},
    {{3, 6}, "Centre of the pupil of the right eye"},
    {{3, 7}, "Left corner of the left eye (outer corner)"},
    {{3, 8}, "Left corner of the right eye (inner corner)"},
    {{3, 9}, "Centre of the lower outer left eyelid"},
    {{3, 10}, "Centre of the lower outer right eyelid"},
    {{3, 11}, "Right corner of the left eye (inner corner)"},
    {{3, 12}, "Right corner of the right eye (outer corner)"},
    {{3, 13}, "Centre of the upper outer left eyelid"},
    {{3, 14}, "Centre of the upper outer right eyelid"},
    {{4, 1}, "Right (inner) corner of the left eyebrow"},
    {{4, 2}, "Left (inner) corner of the right eyebrow"},
    {{4, 3}, "Uppermost point of the left eyebrow"},
    {{4, 4}, "Uppermost point of the right eyebrow"},
    {{4, 5}, "Left (outer) corner of the left eyebrow"},
    {{4, 6}, "Right (outer) corner of the right eyebrow"},
    {{5, 1}, "Centre of the left cheek"},
    {{5, 2}, "Centre of the right cheek"},
    {{5, 3}, "Left cheek bone"},
    {{5, 4}, "Right cheek bone"},
    {{6, 1}, "Tip of the tongue"},
    {{6, 2}, "Centre of the tongue body"},
    {{6, 3}, "Left border of the tongue"},
    {{6, 4}, "Right border of the tongue"},
    {{7, 1}, "Top of the spine / centre of head rotation"},
    {{8, 1}, "Middle point of the outer upper lip contour"},
    {{8, 2}, "Middle point of the outer lower lip contour"},
    {{8, 3}, "Left corner of the outer lip contour"},
    {{8, 4}, "Right corner of the outer lip contour"},
    {{8, 5}, "Outer upper lip contour, midway between 8.3 and 8.1"},
    {{8, 6}, "Outer upper lip contour, midway between 8.4 and 8.1"},
    {{8, 7}, "Outer lower lip contour, midway between 8.3 and 8.2"},
    {{8, 8}, "Outer lower lip contour, midway between 8.4 and 8.2"},
    {{8, 9}, "Right high point of the Cupid's bow"},
    {{8, 10}, "Left high point of the Cupid's bow"},
    {{9, 1}, "Left nostril border"},
    {{9, 2}, "Right nostril border"},
    {{9, 3}, "Nose tip"},
    {{9, 4}, "Bottom right edge of the nose"},
    {{9, 5}, "Bottom left edge of the nose"},
    {{9, 6}, "Right upper edge of the nose bone"},
    {{9, 7}, "Left upper edge of the nose bone"},
    {{9, 8}, "Top of the upper teeth"},
    {{9, 9}, "Bottom of the lower teeth"},
    {{9, 10}, "Bottom of the upper teeth"},
    {{9, 11}, "Top of the lower teeth"},
    {{9, 12}, "Middle lower edge of the nose bone (or nose bump)"},
    {{9, 13}, "Left lower edge of the nose bone"},
    {{9, 14}, "Right lower edge of the nose bone"},
    {{9, 15}, "Bottom middle edge of the nose (base of the nose above the upper lip)"},
    {{10, 1}, "Top of the left ear"},
    {{10, 2}, "Top of the right ear"},
    {{10, 3}, "Back of the left ear"},
    {{10, 4}, "Back of the right ear"},
    {{10, 5}, "Bottom of the left ear lobe"},
    {{10, 6}, "Bottom of the right ear lobe"},
    {{10, 7}, "Lower contact point between the left lobe and the face"},
    {{10, 8}, "Lower contact point between the right lobe and the face"},
    {{10, 9}, "Upper contact point between the left ear and the face"},
    {{10, 10}, "Upper contact point between the right ear and the face"},
    {{11, 1}, "Middle of the border between hair and forehead"},
    {{11, 2}, "Right end of the border between hair and forehead"},
    {{11, 3}, "Left end of the border between hair and forehead"},
    {{11, 4}, "Top of the skull"},
    {{11, 5}, "Hair thickness above 11.4 (top of the hair)"},
    {{11, 6}, "Back of the skull"},
}};

}  // namespace

std::string FdpId::text() const { return std::to_string(group) + "." + std::to_string(index); }

std::span<const FdpInfo> fdpTable() { return kFdps; }

const FdpInfo* findFdp(FdpId id) {
  const auto it = std::lower_bound(kFdps.begin(), kFdps.end(), id,
                                   [](const FdpInfo& row, FdpId key) { return row.id < key; });
  return it != kFdps.end() && it->id == id ? &*it : nullptr;
}

std::optional<FdpId> parseFdpId(std::string_view text) {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  unsigned group = 0;
  unsigned index = 0;
  const char* end = text.data() + text.size();
  const auto g = std::from_chars(text.data(), text.data() + dot, group);
  const auto i = std::from_chars(text.data() + dot + 1, end, index);
  if (g.ec != std::errc() || g.ptr != text.data() + dot || i.ec != std::errc() || i.ptr != end) {
    return std::nullopt;
  }
  if (group > 255 || index > 255) return std::nullopt;
  const FdpId id{static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)};
  return findFdp(id) ? std::optional<FdpId>(id) : std::nullopt;
}

}  // namespace mien::face
