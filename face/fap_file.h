// MPEG-4 FAP sequences and the ASCII `.fap` file (the reference FBA codec's format, as Xface and
// Greta use it). Layout and reader tolerances: docs/mpeg4.md §6.
//
//   <version> <name ...> <fps> <frame_count>      header; the name may contain spaces
//   <68 mask flags 0/1>                            per frame; a 69th flag (Greta) is ignored
//   <frame> <value of each masked FAP ...>         FAP 1 takes 4 integers, FAP 2 takes 6
//
// The reader accepts comments (`#` to the end of a line) anywhere, CRLF, tabs, versions 2.0-2.2,
// decimal values, Greta's one-value form of FAPs 1 and 2, and gaps in frame numbers of up to
// kMaxFapFrameGap frames (missing frames stay all zero). Anything else is an InputError with
// `file:line`.
//
// The header's frame count allocates nothing: frames are stored as their lines are read. A file with more
// frames than its header declares (VREng's eyes.fap has one more), fewer (but one at least), or whose last
// frame is cut short (a mask line without values, or values without their newline at the end of the file:
// that frame is dropped) is read as it is, with one warning in FapSequence::warnings (printed by the `mien`
// commands on stderr, by `mien fap info` in its JSON); declared frames and not one whole: an InputError.
// The writer writes version 2.1 with integer values, as the reference encoder reads them.
#pragma once

#include <bitset>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "face/fap_table.h"

namespace mien::face {

inline constexpr long kMaxFapFrames = 10'000'000;  // frames in one file (over 4 days at 25 fps)
inline constexpr long kMaxFapFrameGap = 1000;      // frame numbers skipped between two frames

// FAP 1: a mouth shape blended from two visemes, viseme1 * blend/63 + viseme2 * (1 - blend/63).
struct VisemeFap {
  std::uint8_t select1 = 0;  // 0..14 (visemes.csv; 0 = none)
  std::uint8_t select2 = 0;  // 0..14
  std::uint8_t blend = 0;    // 0..63
  bool def = false;          // this frame's low-level FAPs define the viseme
  bool operator==(const VisemeFap&) const = default;
};

// FAP 2: expression1 * intensity1/63 + expression2 * intensity2/63.
struct ExpressionFap {
  std::uint8_t select1 = 0;     // 0..6 (expressions.csv; 0 = neutral)
  std::uint8_t intensity1 = 0;  // 0..63
  std::uint8_t select2 = 0;     // 0..6
  std::uint8_t intensity2 = 0;  // 0..63
  bool init_face = false;
  bool def = false;
  bool operator==(const ExpressionFap&) const = default;
};

struct FapFrame {
  std::bitset<kFapCount> mask;  // bit k-1 set when FAP k is present in this frame
  FapValues values{};           // FAPU (AU for rotations); 0 where not masked; slots 0-1 unused
  VisemeFap viseme;             // meaningful when mask[0]
  ExpressionFap expression;     // meaningful when mask[1]
  bool operator==(const FapFrame&) const = default;
};

struct FapSequence {
  std::string version = "2.1";
  std::string name = "mien";
  double fps = 25.0;  // frames per second
  std::vector<FapFrame> frames;
  // What the reader tolerated, one line each ("file:line: ..."): a frame count other than the
  // header's, a last frame cut short. Empty for sequences not read from a file.
  std::vector<std::string> warnings;

  double duration() const { return fps > 0 ? static_cast<double>(frames.size()) / fps : 0.0; }
  // FAP numbers masked in at least one frame, ascending.
  std::vector<int> fapsUsed() const;
};

// Parses `.fap` text; `source` names it in messages. Throws InputError.
FapSequence parseFap(std::string_view text, std::string_view source);
// Reads a `.fap` file. Throws InputError naming the file.
FapSequence readFapFile(const std::filesystem::path& file);

// Formats `sequence` as a version 2.1 `.fap` file. Values are rounded to whole FAPU.
std::string formatFap(const FapSequence& sequence);
// Writes formatFap(sequence) to `file`. Throws RuntimeError when the file cannot be written.
void writeFapFile(const std::filesystem::path& file, const FapSequence& sequence);

}  // namespace mien::face
