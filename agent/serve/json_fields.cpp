#include "agent/serve/json_fields.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

namespace mien::agent::serve {
namespace {

bool hasType(JsonType type, const nlohmann::json& value) {
  switch (type) {
    case JsonType::kAny:
      return true;
    case JsonType::kString:
      return value.is_string();
    case JsonType::kNumber:
      return value.is_number();
    case JsonType::kInteger:
      return value.is_number_integer();
    case JsonType::kCount:
      return value.is_number_unsigned();
    case JsonType::kObject:
      return value.is_object();
    case JsonType::kArray:
      return value.is_array();
  }
  return false;
}

bool isNumeric(JsonType type) {
  return type == JsonType::kNumber || type == JsonType::kInteger || type == JsonType::kCount;
}

bool inRange(const JsonField& field, const nlohmann::json& value) {
  const double x = value.get<double>();
  return x >= field.min && x <= field.max;
}

bool isChoice(const JsonField& field, const nlohmann::json& value) {
  if (field.choices.empty()) return true;
  const auto& text = value.get_ref<const std::string&>();
  return std::find(field.choices.begin(), field.choices.end(), text) != field.choices.end();
}

// The whole description as a predicate: what members of an object field are checked with.
bool accepts(const JsonField& field, const nlohmann::json& value) {
  if (field.nullable && value.is_null()) return true;
  if (field.equals && value != *field.equals) return false;
  if (!hasType(field.type, value)) return false;
  if (isNumeric(field.type) && !inRange(field, value)) return false;
  if (field.type == JsonType::kString && !isChoice(field, value)) return false;
  if (field.type == JsonType::kArray &&
      !std::all_of(value.begin(), value.end(),
                   [&](const nlohmann::json& e) { return hasType(field.element, e); }))
    return false;
  for (const JsonField& member : field.fields) {
    if (!value.contains(member.name)) {
      if (member.required) return false;
      continue;
    }
    if (!accepts(member, value.at(member.name))) return false;
  }
  return true;
}

std::string choicesText(const JsonField& field) {
  if (!field.expected.empty()) return std::string(field.expected);
  std::string out;
  for (std::size_t i = 0; i < field.choices.size(); ++i) {
    if (i > 0) out += i + 1 == field.choices.size() ? " or " : ", ";
    out += field.choices[i];
  }
  return out;
}

}  // namespace

std::string describeJson(const nlohmann::json& value) {
  if (value.is_null()) return "null";
  if (value.is_string()) return quote(value.get<std::string>());
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number()) return value.dump();
  return value.is_object() ? "an object" : "an array";
}

std::string expectedText(const JsonField& field) {
  if (!field.expected.empty()) return std::string(field.expected);
  switch (field.type) {
    case JsonType::kAny:
      return "a value";
    case JsonType::kString:
      return "a string";
    case JsonType::kNumber:
      if (std::isfinite(field.min) && std::isfinite(field.max))
        return "a number in [" + numberText(field.min) + ", " + numberText(field.max) + "]";
      return "a number";
    case JsonType::kInteger:
      return "an integer";
    case JsonType::kCount:
      return "a count";
    case JsonType::kObject:
      return "an object";
    case JsonType::kArray:
      return "an array";
  }
  return "a value";
}

void JsonReader::fail(std::string_view name, std::string_view expected, std::string_view got) const {
  throw JsonFieldError(errorText(style_.where, style_.prefix + std::string(name), expected, got));
}

std::string JsonReader::got(const nlohmann::json& value) const {
  return style_.got_as_json ? value.dump() : describeJson(value);
}

const JsonField& JsonReader::field(std::string_view name) const {
  const auto found =
      std::find_if(fields_.begin(), fields_.end(), [&](const JsonField& f) { return f.name == name; });
  assert(found != fields_.end() && "agent::serve::JsonReader: expected a described field");
  return *found;
}

void JsonReader::rejectUnknownKeys() const {
  for (const auto& item : object_.items()) {
    const std::string& key = item.key();  // not a structured binding: lambdas below capture it
    const auto named = [&](std::string_view name) { return name == key; };
    if (std::any_of(style_.always_allowed.begin(), style_.always_allowed.end(), named) ||
        std::any_of(fields_.begin(), fields_.end(), [&](const JsonField& f) { return f.name == key; }))
      continue;
    std::string expected = "one of: ";
    bool first = true;
    const auto add = [&](std::string_view name) {
      expected += (first ? "" : ", ") + std::string(name);
      first = false;
    };
    for (std::string_view name : style_.always_allowed) add(name);
    for (const JsonField& f : fields_) add(f.name);
    fail("unknown key " + key, expected, quote(key));
  }
}

void JsonReader::checkValue(const JsonField& f, const nlohmann::json& value, std::string_view name) const {
  if (f.nullable && value.is_null()) return;
  const std::string expected = expectedText(f);
  if (f.equals && value != *f.equals) fail(name, expected, got(value));
  if (!hasType(f.type, value)) fail(name, expected, got(value));
  if (isNumeric(f.type) && !inRange(f, value)) fail(name, expected, value.dump());
  if (f.type == JsonType::kString && !isChoice(f, value))
    fail(name, choicesText(f), style_.got_as_json ? value.dump() : quote(value.get<std::string>()));
  if (f.type == JsonType::kArray || !f.fields.empty()) {
    if (!accepts(f, value)) fail(name, expected, value.dump());
  }
}

void JsonReader::check(std::string_view name) const {
  const JsonField& f = field(name);
  if (!object_.contains(name)) {
    if (!f.required) return;
    const std::string_view missing =
        !f.expected_when_missing.empty() ? f.expected_when_missing : style_.missing;
    fail(name, missing.empty() ? expectedText(f) : std::string(missing), "nothing");
  }
  checkValue(f, object_.at(name), name);
}

void JsonReader::checkAll() const {
  for (const JsonField& f : fields_) check(f.name);
}

const nlohmann::json* JsonReader::get(std::string_view name) const {
  check(name);
  const auto found = object_.find(name);
  return found == object_.end() ? nullptr : &*found;
}

std::string JsonReader::text(std::string_view name, std::string fallback) const {
  assert(field(name).type == JsonType::kString &&
         "agent::serve::JsonReader::text(): expected a string field");
  const nlohmann::json* value = get(name);
  return value ? value->get<std::string>() : std::move(fallback);
}

double JsonReader::number(std::string_view name, double fallback) const {
  assert(field(name).type == JsonType::kNumber &&
         "agent::serve::JsonReader::number(): expected a number field");
  const nlohmann::json* value = get(name);
  return value && !value->is_null() ? value->get<double>() : fallback;
}

}  // namespace mien::agent::serve
