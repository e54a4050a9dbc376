#include "agent/marks.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "config/error.h"

namespace mien::agent {
namespace {

// Text builder that collapses runs of spaces, so that removing a mark leaves one space.
void appendTidy(std::string& out, char c) {
  const bool space = std::isspace(static_cast<unsigned char>(c));
  if (space && (out.empty() || out.back() == ' ')) return;
  out.push_back(space ? ' ' : c);
}

}  // namespace

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

bool isIdentifier(std::string_view name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::optional<double> parseNumber(std::string_view text) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  double value = 0;
  const auto result = std::from_chars(begin, end, value);
  if (begin == end || result.ec != std::errc() || result.ptr != end || !std::isfinite(value))
    return std::nullopt;
  return value;
}

MarkedText parseMarks(std::string_view text, std::string_view where) {
  MarkedText out;
  const auto fail = [&](std::string_view mark, std::string_view expected, std::string_view got) {
    throw InputError(
        errorText("agent::parseMarks", std::string(where) + ": mark " + std::string(mark), expected, got));
  };
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ']') fail("]", "a [ before it", "a lone ]");
    if (text[i] != '[') {
      appendTidy(out.text, text[i++]);
      continue;
    }
    const std::size_t close = text.find_first_of("[]", i + 1);
    if (close == std::string_view::npos || text[close] == '[') {
      fail(std::string(text.substr(
               i, std::min<std::size_t>(close == std::string_view::npos ? text.size() - i : close - i, 20))),
           "a closing ]", close == std::string_view::npos ? "the end of the text" : "another [");
    }
    const std::string_view body = trim(text.substr(i + 1, close - i - 1));
    const std::string shown = "[" + std::string(text.substr(i + 1, close - i - 1)) + "]";
    const std::size_t space = body.find_first_of(" \t");
    const std::string_view name = body.substr(0, space);
    const std::string_view argument =
        space == std::string_view::npos ? std::string_view() : trim(body.substr(space));
    Mark mark;
    mark.offset = out.text.size();
    mark.name = std::string(name);
    if (body.empty()) fail(shown, "a gesture or [EMOTION INTENSITY]", "an empty mark");
    if (argument.empty()) {
      const auto gesture = findGesture(name);
      if (!gesture) {
        fail(shown, "a gesture (" + std::string(gestureNames()) + "), [pause SECONDS] or [EMOTION INTENSITY]",
             quote(name));
      }
      mark.kind = Mark::Kind::kGesture;
      mark.gesture = *gesture;
    } else {
      const auto value = parseNumber(argument);
      if (!isIdentifier(name)) fail(shown, "a name of letters, digits and _", quote(name));
      if (name == "pause") {
        if (!value || *value < 0.0 || *value > 10.0) fail(shown, "pause seconds in [0, 10]", quote(argument));
        mark.kind = Mark::Kind::kPause;
      } else {
        if (!value || *value < 0.0 || *value > 1.0) fail(shown, "an intensity in [0, 1]", quote(argument));
        mark.kind = Mark::Kind::kEmotion;
      }
      mark.value = *value;
    }
    out.marks.push_back(std::move(mark));
    i = close + 1;
  }
  while (!out.text.empty() && out.text.back() == ' ') out.text.pop_back();
  for (Mark& mark : out.marks) mark.offset = std::min(mark.offset, out.text.size());
  return out;
}

}  // namespace mien::agent
