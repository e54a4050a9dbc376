// Declarative checks of JSON records: the client messages of `mien serve` and the session
// snapshots it keeps (agent/docs/protocol.md, "Messages" and "Persistence").
//
// A record is described once, as a list of JsonField (name, JSON type, required or not, range or
// choices), in the manner of config::Schema (config/schema.h) for YAML. config::Schema itself
// does not fit: it reads yaml-cpp nodes and words its errors with file:line:column, while these
// records are JSON read from a socket or a snapshot file. A JsonReader checks one object against
// its description and hands the values out:
//
//   constexpr std::string_view kAudio[] = {"binary", "base64", "off"};
//   constexpr JsonField kSetFormat[] = {{.name = "audio", .type = JsonType::kString, .choices = kAudio}};
//   JsonReader in(message, kSetFormat, kMessageStyle);
//   in.rejectUnknownKeys();                           // before any value is checked
//   if (const nlohmann::json* audio = in.get("audio")) ... // checked when read
//
// Errors have mien's one wording (config/error.h errorText), thrown as JsonFieldError:
//   type or range:  WHERE(): PREFIX NAME, expected EXPECTED but got GOT
//   missing:        WHERE(): PREFIX NAME, expected EXPECTED (or the style's missing text) but got nothing
//   unknown key:    WHERE(): unknown key KEY, expected one of: ALWAYS..., NAMES... but got "KEY"
// EXPECTED is the field's `expected` text when it has one (every error of the field then says
// it); otherwise it follows from the type: "a string", "a number", "a number in [LO, HI]" (%g),
// "an object", "an array", and for choices "A, B or C". GOT is, in the message style, the
// value's kind for type errors ("an object", "5", "\"high\""), its JSON for range errors and the
// quoted text for choices; in the snapshot style, always the value's JSON.
//
// A field is checked when it is read (get()) or by check()/checkAll(), so a handler decides the
// order in which its fields are checked and that order is the order of its errors.
#pragma once

#include <limits>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "config/error.h"

namespace mien::agent::serve {

enum class JsonType : unsigned char {
  kAny,  // any value
  kString,
  kNumber,   // integer or floating point
  kInteger,  // a signed or unsigned integer
  kCount,    // an unsigned integer
  kObject,
  kArray,
};

struct JsonField {
  std::string_view name;
  JsonType type = JsonType::kAny;
  bool required = false;
  bool nullable = false;  // null is accepted (and read as null) besides the type
  double min = -std::numeric_limits<double>::infinity();  // inclusive bounds of numbers
  double max = std::numeric_limits<double>::infinity();
  std::span<const std::string_view> choices;  // kString: the accepted texts
  const nlohmann::json* equals = nullptr;     // the one accepted value (compared as JSON values)
  JsonType element = JsonType::kAny;          // kArray: the type of every element
  std::span<const JsonField> fields;          // kObject: members checked with it; an error names this field
  std::string_view expected;                  // the wording of every error of the field; empty: from the type
  std::string_view expected_when_missing;     // the wording when it is missing; empty: the style's
};

// How a record's errors are worded: where they come from and how values are shown.
struct JsonStyle {
  std::string_view where;    // "agent::Session::handle"
  std::string prefix;        // before each field name, e.g. "DIR/session-3.json: "
  bool got_as_json = false;  // GOT is the value's JSON (snapshots); else as described above
  std::string_view missing;  // EXPECTED of a missing field; empty: the field's EXPECTED
  std::span<const std::string_view> always_allowed;  // keys besides the fields (rejectUnknownKeys)
};

// An error found by a JsonReader: the full errorText() wording.
class JsonFieldError : public InputError {
 public:
  using InputError::InputError;
};

// Reads one JSON object against its description. Holds references: `object`, `fields` and `style`
// must outlive it. The caller has checked that `object` is an object.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::span<const JsonField> fields, const JsonStyle& style)
      : object_(object), fields_(fields), style_(style) {}

  // Throws for the first key (in the object's order) that is neither a field nor always allowed.
  void rejectUnknownKeys() const;
  // Checks field `name` (it must be described): throws when it is missing and required, or
  // present and breaking its description.
  void check(std::string_view name) const;
  // check() of every field, in the description's order.
  void checkAll() const;
  // The checked value of field `name`, or nullptr when it is absent.
  const nlohmann::json* get(std::string_view name) const;
  bool has(std::string_view name) const { return object_.contains(name); }

  std::string text(std::string_view name, std::string fallback = {}) const;
  double number(std::string_view name, double fallback = 0.0) const;

  // Throws `NAME, expected EXPECTED but got GOT` in this record's wording, for the checks a
  // description cannot hold (names of the emotion model, gestures ...).
  [[noreturn]] void fail(std::string_view name, std::string_view expected, std::string_view got) const;
  // The value as its GOT text in this record's style (a type error's).
  std::string got(const nlohmann::json& value) const;

 private:
  const JsonField& field(std::string_view name) const;
  void checkValue(const JsonField& field, const nlohmann::json& value, std::string_view name) const;

  const nlohmann::json& object_;
  std::span<const JsonField> fields_;
  const JsonStyle& style_;
};

// What a type error of `field` expects: its `expected` text, or "a string", "a number in [0, 1]" ...
std::string expectedText(const JsonField& field);
// The value as a message error shows it: null, true, 5, "text", an object, an array.
std::string describeJson(const nlohmann::json& value);

}  // namespace mien::agent::serve
