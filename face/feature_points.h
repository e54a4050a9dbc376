// MPEG-4 feature points (FDPs): ids, the 84-point table, and parsing of "group.index" names.
//
// Source: ISO/IEC 14496-2 Annex C (docs/mpeg4.md §9; groups 2-11, group
// sizes 14, 14, 6, 4, 4, 1, 10, 15, 10, 6). Left and right are the face's own.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mien::face {

// A feature point id such as 2.1 (bottom of the chin). Ordered by group, then index.
struct FdpId {
  std::uint8_t group = 0;  // 2..11; 0 means "none"
  std::uint8_t index = 0;  // 1-based within the group

  constexpr bool valid() const { return group != 0; }
  constexpr auto operator<=>(const FdpId&) const = default;
  std::string text() const;  // "2.1"
};

struct FdpInfo {
  FdpId id;
  std::string_view description;
};

inline constexpr int kFdpCount = 84;

// All 84 standard feature points, sorted by id.
std::span<const FdpInfo> fdpTable();

// The table row of `id`, or nullptr when `id` is not a standard feature point.
const FdpInfo* findFdp(FdpId id);

// Parses "group.index" (e.g. "8.3"). Returns nullopt for malformed text or a non-standard id.
std::optional<FdpId> parseFdpId(std::string_view text);

}  // namespace mien::face
