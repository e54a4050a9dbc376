// The 68 MPEG-4 Facial Animation Parameters, compiled into code.
//
// Source: the FAP table of ISO/IEC 14496-2 (Annex C); summarised in docs/mpeg4.md §3.
// Coordinates: right-handed, +y up, +z out of the face, +x to the face's own left.
//
// A low-level FAP k with value v moves its feature point by v * FAPU(k) along `axis`, times `sign`.
// Rotations (23-26 eyeballs, 48-50 head) are v * 1e-5 rad about `axis`; a positive angle about the
// axis gives the standard's positive motion (eyes/head yaw left, pitch down, head roll right).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "face/feature_points.h"

namespace mien::face {

inline constexpr int kFapCount = 68;

// One frame of FAP values, index k-1 for FAP k. Low-level values are in FAPU (AU for rotations).
// Slots 0 and 1 (the high-level FAPs) are unused here; see HighLevelFaps in fap_file.h.
using FapValues = std::array<float, kFapCount>;

// The unit a FAP value is measured in. Lengths are measured on the neutral face, divided by 1024.
enum class FapUnit : std::uint8_t {
  kNone,   // high-level FAPs 1 and 2
  kIrisd,  // iris diameter (3.1.y - 3.3.y) / 1024
  kEs,     // eye separation (3.5.x - 3.6.x) / 1024
  kEns,    // eye-nose separation (3.5.y - 9.15.y) / 1024
  kMns,    // mouth-nose separation (9.15.y - 2.2.y) / 1024
  kMw,     // mouth width (8.3.x - 8.4.x) / 1024
  kAu,     // angle unit: 1e-5 rad, the same for every face
};

enum class Motion : std::uint8_t {
  kHighLevel,  // FAP 1 (viseme) and 2 (expression)
  kTranslate,  // moves `fdp` along `axis` * `sign`
  kRotate,     // rotates a rigid part (eyeball, head) about `axis`
  kScale,      // pupil dilation (29, 30)
  kCurl,       // tongue roll (47): the tongue's sides curl up
};

struct FapInfo {
  std::uint8_t number;       // 1..68
  std::string_view name;     // e.g. "open_jaw"; names, not numbers, differ between sources
  FapUnit unit;
  Motion motion;
  std::uint8_t axis;         // 0 = x, 1 = y, 2 = z
  std::int8_t sign;          // +1 or -1: the standard's positive motion along/about `axis`
  bool unidirectional;       // "U" FAPs take only values >= 0 (3, 14, 41, 42, 47)
  FdpId fdp;                 // the feature point it moves; none for rotations and eyeball thrust
  FdpId fdp2;                // a second point (tongue roll moves 6.3 and 6.4)
  std::uint8_t group;        // FAP group 1..10
  std::uint16_t quant_step;  // bitstream quantiser step QP
  std::uint16_t iframe_max;  // default I-frame symbol range (0 where not defined)
  std::uint16_t pframe_max;  // default P-frame symbol range
};

// All 68 FAPs in number order: fapTable()[k - 1] describes FAP k.
std::span<const FapInfo, kFapCount> fapTable();

// FAP k's row. Precondition: 1 <= k <= 68.
const FapInfo& fapInfo(int number);

// The FAP number for a name such as "open_jaw", or nullopt.
std::optional<int> findFap(std::string_view name);

// The unit's symbol as written in the standard ("MNS", "AU" ...).
std::string_view unitName(FapUnit unit);

}  // namespace mien::face
