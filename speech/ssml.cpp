#include "speech/ssml.h"

#include <algorithm>
#include <array>
#include <charconv>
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

// The values SSML 1.1 gives each attribute (§3.2.3 break, §3.2.4 prosody, §3.2.2 emphasis), as
// `checkValue` reads them: "" when `value` is one, else what is expected.
struct ValueRule {
  std::string_view element, attribute;
  std::array<std::string_view, 7> keywords;  // "" ends the list
  std::array<std::string_view, 3> units;     // of a number: "%" "Hz" "st" "dB" "s" "ms"; "" ends the list
  bool signed_number;                        // a number may carry + or -
  double most;                               // the largest number (in the unit's own terms)
};
constexpr std::array<ValueRule, 6> kValueRules{{
    {"break", "time", {}, {"s", "ms", ""}, false, 10.0},  // as a [pause] mark: at most 10 s
    {"break", "strength", {"none", "x-weak", "weak", "medium", "strong", "x-strong", ""}, {}, false, 0},
    {"prosody",
     "rate",
     {"x-slow", "slow", "medium", "fast", "x-fast", "default", ""},
     {"%", "", ""},
     false,
     1000},
    {"prosody",
     "pitch",
     {"x-low", "low", "medium", "high", "x-high", "default", ""},
     {"%", "Hz", "st"},
     true,
     1000},
    {"prosody",
     "volume",
     {"silent", "x-soft", "soft", "medium", "loud", "x-loud", "default"},
     {"dB", "%", ""},
     true,
     1000},
    {"emphasis", "level", {"strong", "moderate", "none", "reduced", "", "", ""}, {}, false, 0},
}};
// The longest <mark name>.
constexpr std::size_t kMaxMarkName = 256;

std::string checkValue(std::string_view element, std::string_view attribute, std::string_view value) {
  if (element == "mark" && attribute == "name") {
    return value.size() <= kMaxMarkName ? "" : "a name of at most " + std::to_string(kMaxMarkName) + " bytes";
  }
  const auto rule = std::find_if(kValueRules.begin(), kValueRules.end(), [&](const ValueRule& r) {
    return r.element == element && r.attribute == attribute;
  });
  if (rule == kValueRules.end()) return "";
  std::string expected;
  for (std::string_view keyword : rule->keywords) {
    if (keyword.empty()) break;
    if (keyword == value) return "";
    expected += (expected.empty() ? "" : ", ") + std::string(keyword);
  }
  for (std::string_view unit : rule->units) {
    if (unit.empty()) break;
    if (!value.ends_with(unit)) continue;
    std::string_view number = value.substr(0, value.size() - unit.size());
    // "ms" ends with "s": the longer unit is listed first where both are.
    if (unit == "s" && number.ends_with('m')) continue;
    if (rule->signed_number && (number.starts_with('+') || number.starts_with('-'))) number.remove_prefix(1);
    double amount = 0;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), amount);
    const double most = unit == "ms" ? rule->most * 1000 : rule->most;
    if (!number.empty() && error == std::errc() && end == number.data() + number.size() && amount >= 0 &&
        amount <= most)
      return "";
  }
  for (std::string_view unit : rule->units) {
    if (unit.empty()) break;
    expected += (expected.empty() ? "" : " or ") + std::string(rule->signed_number ? "[+-]" : "") + "N" +
                std::string(unit) + " (N at most " +
                numberText(unit == "ms" ? rule->most * 1000 : rule->most) + ")";
  }
  return expected;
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
      const std::string_view value = tag.substr(at + 1, end - at - 1);
      if (const std::string expected = checkValue(name, attribute, value); !expected.empty())
        fail(what, expected, quote(value));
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
