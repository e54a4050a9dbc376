// The dialogue-mark language: the inline marks of a spoken line, shared by dialogue scripts, the
// server's `say` message and the live view's typed lines (agent/docs/dialogue-scripts.md).
//
//   "Good [joy 0.8] news [pause 0.3] today. [nod]"
//
// A mark is [GESTURE] (nod, shake, blink, look_away, look_at), [pause SECONDS] with seconds in
// [0, 10], or [EMOTION INTENSITY] with intensity in [0, 1] and EMOTION a name of letters, digits and
// _ (the emotion model checks the name later). Marks are removed from the text, runs of spaces
// collapse to one, and each mark keeps the byte offset of the plain text where it stood.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/behaviour.h"

namespace mien::agent {

// An inline mark of a `say` text, at a byte offset of the plain text.
struct Mark {
  enum class Kind : std::uint8_t { kEmotion, kGesture, kPause };
  Kind kind = Kind::kEmotion;
  std::size_t offset = 0;  // bytes into MarkedText::text where the mark stood
  std::string name;        // emotion name, or the gesture's name; "pause" for pauses
  double value = 0.0;      // emotion intensity 0..1, or pause seconds
  Gesture gesture = Gesture::kNod;
  bool operator==(const Mark&) const = default;
};

struct MarkedText {
  std::string text;  // marks removed, variables substituted, spaces tidied
  std::vector<Mark> marks;
};

// Parses the marks of a say text (variables are substituted later). Throws InputError whose
// message names the mark; `where` prefixes it (e.g. "scenes.lobby.on_enter[0].say").
MarkedText parseMarks(std::string_view text, std::string_view where);

// The lexical rules marks and scripts share: a name of letters, digits and _ not starting with a
// digit; a finite decimal number (an optional leading +, as std::from_chars reads it otherwise);
// text without its leading and trailing white space.
bool isIdentifier(std::string_view name);
std::optional<double> parseNumber(std::string_view text);
std::string_view trim(std::string_view text);

}  // namespace mien::agent
