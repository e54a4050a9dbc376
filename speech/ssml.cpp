#include "speech/ssml.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "config/error.h"

namespace mien::speech {
namespace {

struct Element {
  std::string_view name;
  std::array<std::string_view, 3> attributes;
};

constexpr std::array<Element, 5> kElements{{
    {"speak", {"xml:lang", "version", "xmlns"}},
    {"break", {"time", "strength", ""}},
    {"prosody", {"rate", "pitch", "volume"}},
    {"emphasis", {"level", "", ""}},
    {"mark", {"name", "", ""}},
}};

constexpr std::string_view kElementList = "<speak>, <break>, <prosody>, <emphasis> or <mark>";

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

bool isNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == ':' || c == '-' ||
         c == '_' || c == '.';
}

}  // namespace

void checkSsml(std::string_view ssml, std::string_view where) {
  std::vector<std::string_view> open;  // elements opened and not yet closed, outermost first
  const auto fail = [&](const std::string& what, std::string_view expected, std::string_view got) {
    throw InputError(errorText(where, what, expected, got));
  };
  for (std::size_t i = 0; i < ssml.size(); ++i) {
    if (ssml[i] == '&') {
      const std::size_t end = ssml.find(';', i);
      const std::string_view entity = ssml.substr(i, end == std::string_view::npos ? 12 : end - i + 1);
      const bool named = entity == "&amp;" || entity == "&lt;" || entity == "&gt;" || entity == "&quot;" ||
                         entity == "&apos;";
      const bool numeric =
          entity.size() > 3 && entity.size() <= 10 && entity[1] == '#' && entity.back() == ';' &&
          std::all_of(entity.begin() + 2, entity.end() - 1, [](char c) {
            return (c >= '0' && c <= '9') || c == 'x' || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
          });
      if (!named && !numeric) {
        fail("SSML entity", "&amp; &lt; &gt; &quot; &apos; or &#NUMBER;", quote(entity));
      }
      continue;
    }
    if (ssml[i] != '<') continue;
    const std::size_t close = ssml.find('>', i);
    if (close == std::string_view::npos) fail("SSML tag", "a tag closed by >", quote(ssml.substr(i)));
    std::string_view tag = ssml.substr(i + 1, close - i - 1);
    i = close;
    if (tag.starts_with('!') || tag.starts_with('?')) {
      fail("SSML markup", "elements only (" + std::string(kElementList) + ")",
           quote("<" + std::string(tag) + ">"));
    }
    const bool closing = tag.starts_with('/');
    if (closing) tag.remove_prefix(1);
    const bool empty = tag.ends_with('/');
    if (empty) tag.remove_suffix(1);
    std::size_t at = 0;
    while (at < tag.size() && isNameChar(tag[at])) ++at;
    const std::string_view name = tag.substr(0, at);
    const auto element = std::find_if(kElements.begin(), kElements.end(),
                                      [&](const Element& known) { return known.name == name; });
    if (element == kElements.end())
      fail("SSML element <" + std::string(name) + ">", kElementList, quote(name));
    // Attributes: name="value" or name='value'.
    while (true) {
      while (at < tag.size() && isSpace(tag[at])) ++at;
      if (at == tag.size()) break;
      const std::size_t name_start = at;
      while (at < tag.size() && isNameChar(tag[at])) ++at;
      const std::string_view attribute = tag.substr(name_start, at - name_start);
      const std::string what = "SSML attribute " + std::string(attribute) + " of <" + std::string(name) + ">";
      if (closing || attribute.empty() ||
          std::find(element->attributes.begin(), element->attributes.end(), attribute) ==
              element->attributes.end() ||
          at >= tag.size() || tag[at] != '=') {
        std::string allowed;
        for (std::string_view known : element->attributes) {
          if (!known.empty()) allowed += (allowed.empty() ? "" : ", ") + std::string(known);
        }
        fail(what, closing ? "none on a closing tag" : "one of: " + allowed + ", as NAME=\"VALUE\"",
             quote(tag.substr(name_start)));
      }
      ++at;
      const char quote_char = at < tag.size() ? tag[at] : '\0';
      const std::size_t end =
          quote_char == '"' || quote_char == '\'' ? tag.find(quote_char, at + 1) : std::string_view::npos;
      if (end == std::string_view::npos) fail(what, "a quoted value", quote(tag.substr(name_start)));
      at = end + 1;
    }
    // Elements nest: each closing tag closes the innermost open element.
    if (closing) {
      if (open.empty() || open.back() != name) {
        fail("SSML closing tag </" + std::string(name) + ">",
             open.empty() ? "no closing tag (no element is open)"
                          : "</" + std::string(open.back()) + "> first",
             quote(name));
      }
      open.pop_back();
    } else if (!empty) {
      open.push_back(name);
    }
  }
  if (!open.empty()) {
    fail("SSML element <" + std::string(open.back()) + ">",
         "its closing tag </" + std::string(open.back()) + ">", "the end of the text");
  }
}

}  // namespace mien::speech
